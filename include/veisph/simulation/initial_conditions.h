// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_simulation_initial_conditions_h
#define veisph_simulation_initial_conditions_h

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /** Subsection Initial conditions: the fluid region and the initial velocity. */
  struct InitialConditions
  {
    /** (u; v) as expressions of x, y. */
    std::string velocity = "0; 0";
    /** Lattice points where this expression of x, y is > 0 are fluid. */
    std::string fluid_region = "1";

    /** Declare the entries of subsection Initial conditions. */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check them; @p source names the input in messages. */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source);
  };
} // namespace veisph

#endif
