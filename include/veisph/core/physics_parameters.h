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
    /** Whether the case gave 'Reynolds number' and 'Weissenberg number' (else they follow from Ra, Pr, El). */
    bool reynolds_given    = false;
    bool weissenberg_given = false;
    /** f = (f_x; f_y) as expressions of x, y, t. */
    std::string body_force     = "0; 0";
    bool        ale_correction = true;

    /** Re: as given, or sqrt(Ra/Pr). */
    double
    reynolds_number() const;

    /** Wi: as given, or El Re. */
    double
    weissenberg_number() const;

    /** Declare the flow entries of subsection Physics. */
    static void
    declare(dealii::ParameterHandler &prm);

    /**
     * Read and check them; @p source names the input in messages.
     *
     * Re and Wi, when given, win over Ra, Pr and El: Pr stays as set (1 by
     * default) and Ra = Re^2 Pr, or Pr = Ra/Re^2 if only Ra is set; El =
     * Wi/Re. Each derived group is written back into @p prm, so that
     * used.prm states them all. A case that sets a group together with all
     * the groups it follows from is refused unless they agree to 1e-9
     * relative; a --set of Re or Wi wins over Ra, Pr or El from the case
     * file (which are then derived again), so that a resumed run's
     * used.prm, which states every group, can be given a new Re or Wi.
     */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source);

  private:
    /** The Re and Wi rule of parse(), inside subsection Physics. */
    void
    parse_groups(dealii::ParameterHandler &prm, const std::string &source);

    double reynolds    = 1.0;
    double weissenberg = 0.0;
  };
} // namespace veisph

#endif
