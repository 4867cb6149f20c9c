// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>

#include <veisph/core/expression.h>
#include <veisph/simulation/initial_conditions.h>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  InitialConditions::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Initial conditions");
    {
      prm.declare_entry("Velocity", "0; 0", Patterns::Anything(), "Initial velocity (u; v) as expressions of x, y.");
      prm.declare_entry("Fluid region", "1", Patterns::Anything(),
                        "Lattice points where this expression of x, y is > 0 (and inside the geometry) are fluid.");
    }
    prm.leave_subsection();
  }



  void
  InitialConditions::parse(ParameterHandler &prm, const std::string &source)
  {
    prm.enter_subsection("Initial conditions");
    velocity     = prm.get("Velocity");
    fluid_region = prm.get("Fluid region");
    prm.leave_subsection();
    check_expression(velocity, 2, source, "Initial conditions", "Velocity");
    check_expression(fluid_region, 1, source, "Initial conditions", "Fluid region");
  }
} // namespace veisph
