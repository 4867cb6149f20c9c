// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>

#include <veisph/core/expression.h>
#include <veisph/core/input_error.h>
#include <veisph/core/physics_parameters.h>

#include <cmath>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  double
  PhysicsParameters::reynolds_number() const
  {
    return std::sqrt(rayleigh_number / prandtl_number);
  }



  double
  PhysicsParameters::weissenberg_number() const
  {
    return elasticity_number * reynolds_number();
  }



  void
  PhysicsParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Physics");
    {
      prm.declare_entry("Viscosity ratio", "1.0", Patterns::Double(0, 1), "beta = eta_s / eta_0.");
      prm.declare_entry("Prandtl number", "1.0", Patterns::Double(0), "Pr; Re = sqrt(Ra/Pr).");
      prm.declare_entry("Rayleigh number", "1.0", Patterns::Double(0), "Ra; Re = sqrt(Ra/Pr).");
      prm.declare_entry("Elasticity number", "0.0", Patterns::Double(0), "El; Wi = El Re.");
      prm.declare_entry("Body force", "0; 0", Patterns::Anything(),
                        "Body force f = (f_x; f_y) as expressions of x, y and t (muparser syntax).");
      prm.declare_entry("ALE velocity correction", "true", Patterns::Bool(),
                        "Include the shifting correction u_s . grad u of the arbitrary Lagrangian-Eulerian "
                        "momentum equation (the reference code has it disabled). It corrects the velocity for the "
                        "shifting displacement: Taylor-Green KE-rate error +1.79% instead of +2.29% at dx = 1/50, "
                        "plane Couette late-time error 6e-7 instead of 6e-5 (doc/benchmarks.md).");
    }
    prm.leave_subsection();
  }



  void
  PhysicsParameters::parse(ParameterHandler &prm, const std::string &source)
  {
    prm.enter_subsection("Physics");
    viscosity_ratio   = prm.get_double("Viscosity ratio");
    prandtl_number    = prm.get_double("Prandtl number");
    rayleigh_number   = prm.get_double("Rayleigh number");
    elasticity_number = prm.get_double("Elasticity number");
    body_force        = prm.get("Body force");
    ale_correction    = prm.get_bool("ALE velocity correction");
    prm.leave_subsection();
    require_positive(prandtl_number, source, "Physics", "Prandtl number");
    require_positive(rayleigh_number, source, "Physics", "Rayleigh number");
    check_expression(body_force, 2, source, "Physics", "Body force");
  }
} // namespace veisph
