// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_simulation_free_surface_parameters_h
#define veisph_simulation_free_surface_parameters_h

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /**
   * Subsection Free surface: whether the fluid has a free surface (a fluid
   * region that leaves part of the domain empty needs one), and the
   * threshold of its detection.
   */
  struct FreeSurfaceParameters
  {
    bool enable = false;
    /** beta_0 of the detection threshold beta_i = beta_0 + 0.5 max(C_i - 1, -0.2). */
    double threshold = 1.4;

    /** Declare the entries of subsection Free surface. */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read them; @p source names the input in messages. */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source);
  };
} // namespace veisph

#endif
