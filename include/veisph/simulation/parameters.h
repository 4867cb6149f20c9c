// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_simulation_parameters_h
#define veisph_simulation_parameters_h

#include <veisph/boundary/geometry_parameters.h>
#include <veisph/core/physics_parameters.h>
#include <veisph/io/checkpoint_parameters.h>
#include <veisph/io/output_parameters.h>
#include <veisph/particles/parallel_parameters.h>
#include <veisph/pressure/pressure_solver_parameters.h>
#include <veisph/pressure/viscous_solver_parameters.h>
#include <veisph/rheology/rheology_parameters.h>
#include <veisph/simulation/flow_rate_control.h>
#include <veisph/simulation/free_surface_parameters.h>
#include <veisph/simulation/initial_conditions.h>
#include <veisph/simulation/shifting_parameters.h>
#include <veisph/simulation/time_parameters.h>
#include <veisph/sph/discretisation_parameters.h>
#include <veisph/thermal/temperature_parameters.h>

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /**
   * All run-time parameters of a case, one member per subsection of the
   * .prm file. Each subsystem declares and parses its own subsection next to
   * its code (for example PressureSolverParameters in
   * pressure/pressure_solver_parameters.h); this class only calls them, in a
   * fixed order, and passes on what a subsection's checks need from another.
   * A check that fails throws a message naming the file, the subsection, the
   * entry and what is allowed. Every selection is an enum from here on.
   */
  struct Parameters
  {
    TimeParameters           time;
    DiscretisationParameters discretisation;
    /** The flow entries of subsection Physics. */
    PhysicsParameters physics;
    /** Subsection 'Flow rate control'. */
    FlowRateParameters flow_rate;
    /** The constitutive model's entries of subsection Physics. */
    RheologyParameters       rheology;
    InitialConditions        initial_conditions;
    GeometryParameters       geometry;
    PressureSolverParameters pressure_solver;
    /** The linear solver of the implicit viscous step ('Time/Viscous scheme'). */
    ViscousSolverParameters viscous_solver;
    ShiftingParameters      shifting;
    OutputParameters        output;
    ParallelParameters      parallel;
    CheckpointParameters    checkpoint;
    TemperatureParameters   temperature;
    FreeSurfaceParameters   free_surface;

    /** Name of the input (file name or "<default case>") for messages. */
    std::string source = "<input>";

    /** Declare every entry in @p prm. */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read every entry from @p prm and validate. */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source_name);
  };

  /** The embedded default case (a short Newtonian Poiseuille channel). */
  extern const char *default_case_prm;
} // namespace veisph

#endif
