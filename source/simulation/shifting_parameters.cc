// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>

#include <veisph/core/input_error.h>
#include <veisph/simulation/shifting_parameters.h>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  const Selection<ShiftingDiffusion> shifting_diffusion_names{{"fixed", ShiftingDiffusion::fixed},
                                                              {"advective", ShiftingDiffusion::advective}};



  void
  ShiftingParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Shifting");
    {
      prm.declare_entry("Enable", "true", Patterns::Bool(), "Fickian particle shifting (Lind et al. 2012).");
      prm.declare_entry("Coefficient", "0.25", Patterns::Double(0), "D = C h^2 in dr = -D grad C.");
      prm.declare_entry("Tensile coefficient", "0.25", Patterns::Double(0), "R in 1 + R (W/W(dx))^n.");
      prm.declare_entry("Tensile exponent", "4", Patterns::Double(0), "n in 1 + R (W/W(dx))^n.");
      prm.declare_entry("Maximum shift", "0.1", Patterns::Double(0), "Limit of |dr| in units of h.");
      prm.declare_entry("Diffusion", "fixed", Patterns::Selection(shifting_diffusion_names.pattern()),
                        "Shifting diffusivity D in dr = -D grad C: 'fixed', D = C h^2 every step ('Coefficient'; "
                        "Lind et al. 2012, the reference code), or 'advective', D = C h^2 min(1, dt / dt_CFL) with "
                        "dt_CFL the step's CFL bound: the same where the CFL limit sets the time step, less where "
                        "the viscous (or another) limit makes the steps shorter, so that the shifting per unit "
                        "time does not grow as dt ~ h^2 -> 0.");
    }
    prm.leave_subsection();
  }



  void
  ShiftingParameters::parse(ParameterHandler &prm, const std::string &source)
  {
    prm.enter_subsection("Shifting");
    enable              = prm.get_bool("Enable");
    coefficient         = prm.get_double("Coefficient");
    tensile_coefficient = prm.get_double("Tensile coefficient");
    tensile_exponent    = prm.get_double("Tensile exponent");
    maximum_shift       = prm.get_double("Maximum shift");
    diffusion           = shifting_diffusion_names.parse(prm.get("Diffusion"));
    prm.leave_subsection();
    if (maximum_shift > 0.5)
      input_error(source, "Shifting", "Maximum shift", "must be at most 0.5 (units of h)");
  }
} // namespace veisph
