// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>

#include <veisph/core/input_error.h>
#include <veisph/simulation/free_surface_parameters.h>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  FreeSurfaceParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Free surface");
    {
      prm.declare_entry("Enable", "false", Patterns::Bool(),
                        "The fluid has a free surface: in every step the particles whose position divergence "
                        "div r_i = -sum_j r_ij . V grad W_ij (2 in the bulk) is at most the threshold are surface "
                        "particles, with p = 0 (Dirichlet rows of the pressure Poisson equation) and shifting "
                        "along the surface only. Needed when 'Initial conditions/Fluid region' leaves part of "
                        "the domain empty (a scene without it is refused). Use it with 'Discretisation/Pressure "
                        "Laplacian = consistent' (the Morris form is not exact under the surface, and a warning "
                        "says so). false: the fluid fills the domain.");
      prm.declare_entry("Threshold", "1.4", Patterns::Double(0),
                        "beta_0 of the detection threshold beta_i = beta_0 + 0.5 max(C_i - 1, -0.2), "
                        "C_i = V (sum_j W_ij + W(0)) the kernel sum; between 1 and 2.");
    }
    prm.leave_subsection();
  }



  void
  FreeSurfaceParameters::parse(ParameterHandler &prm, const std::string &source)
  {
    prm.enter_subsection("Free surface");
    enable    = prm.get_bool("Enable");
    threshold = prm.get_double("Threshold");
    prm.leave_subsection();
    if (!(threshold > 1 && threshold < 2))
      input_error(source, "Free surface", "Threshold",
                  "is " + std::to_string(threshold) +
                    "; allowed is 1 < beta_0 < 2 (div r is 2 in the bulk and about 1 at a flat surface)");
  }
} // namespace veisph
