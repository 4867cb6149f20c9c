// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>

#include <veisph/simulation/parameters.h>
#include <veisph/simulation/reference_solution_check.h>

namespace veisph
{
  void
  Parameters::declare(dealii::ParameterHandler &prm)
  {
    TimeParameters::declare(prm);
    DiscretisationParameters::declare(prm);
    PhysicsParameters::declare(prm);
    FlowRateParameters::declare(prm);
    RheologyParameters::declare(prm);
    InitialConditions::declare(prm);
    GeometryParameters::declare(prm);
    PressureSolverParameters::declare(prm);
    ViscousSolverParameters::declare(prm);
    ShiftingParameters::declare(prm);
    OutputParameters::declare(prm);
    ParallelParameters::declare(prm);
    CheckpointParameters::declare(prm);
    TemperatureParameters::declare(prm);
    FreeSurfaceParameters::declare(prm);
  }



  void
  Parameters::parse(dealii::ParameterHandler &prm, const std::string &source_name)
  {
    source = source_name;
    time.parse(prm, source);
    discretisation.parse(prm, source);
    physics.parse(prm, source);
    flow_rate.parse(prm, source);
    rheology.parse(prm, source, physics);
    initial_conditions.parse(prm, source);
    geometry.parse(prm, source);
    pressure_solver.parse(prm, source, discretisation, geometry);
    viscous_solver.parse(prm, source);
    shifting.parse(prm, source);
    output.parse(prm, source);
    parallel.parse(prm);
    checkpoint.parse(prm);
    temperature.parse(prm, source, geometry);
    free_surface.parse(prm, source);
    check_reference_solution(*this);
  }
} // namespace veisph
