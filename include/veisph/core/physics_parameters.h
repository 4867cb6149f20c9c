// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_core_physics_parameters_h
#define veisph_core_physics_parameters_h

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /**
   * The flow entries of subsection Physics: the dimensionless groups of the
   * VEISPH description, the body force and the ALE velocity correction. (The
   * constitutive model's entries of the same subsection are
   * RheologyParameters.)
   */
  struct PhysicsParameters
  {
    double viscosity_ratio   = 1.0;
    double prandtl_number    = 1.0;
    double rayleigh_number   = 1.0;
    double elasticity_number = 0.0;
    /** f = (f_x; f_y) as expressions of x, y, t. */
    std::string body_force     = "0; 0";
    bool        ale_correction = true;

    /** Re = sqrt(Ra/Pr). */
    double
    reynolds_number() const;

    /** Wi = El Re. */
    double
    weissenberg_number() const;

    /** Declare the flow entries of subsection Physics. */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check them; @p source names the input in messages. */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source);
  };
} // namespace veisph

#endif
