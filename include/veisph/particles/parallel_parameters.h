// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_particles_parallel_parameters_h
#define veisph_particles_parallel_parameters_h

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /** Subsection Parallel: load balancing of the background mesh among the ranks. */
  struct ParallelParameters
  {
    /** Repartition the background mesh by particle count when the ranks' loads differ. */
    bool load_balancing = true;
    /** Steps between load checks. */
    unsigned int balance_interval = 50;
    /** Repartition when max / mean of the owned particles exceeds this. */
    double imbalance_threshold = 1.05;

    /** Declare the entries of subsection Parallel. */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read them (their patterns check them). */
    void
    parse(dealii::ParameterHandler &prm);
  };
} // namespace veisph

#endif
