// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_simulation_time_parameters_h
#define veisph_simulation_time_parameters_h

#include <veisph/core/selection.h>

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /** How the projection advances in time ('Time/Scheme'). */
  enum class TimeScheme
  {
    /** The reference's first-order projection: the pressure gradient of the step's end. */
    euler,
    /** Velocity Verlet: the mean of the pressure gradients of the step's start and end. */
    verlet
  };

  /** The names of TimeScheme in the case file. */
  extern const Selection<TimeScheme> time_scheme_names;

  /** How the prediction treats the solvent viscous term ('Time/Viscous scheme'). */
  enum class ViscousScheme
  {
    /** Forward Euler, nu lap u^n (the viscous time-step limit applies). */
    explicit_euler,
    /** Backward Euler, nu lap u*: one vector Helmholtz system per step (ViscousSolver). */
    backward_euler,
    /** Crank-Nicolson, nu (lap u^n + lap u*)/2: the same system with dt/2. */
    crank_nicolson
  };

  /** The names of ViscousScheme in the case file: "explicit", "implicit", "crank-nicolson". */
  extern const Selection<ViscousScheme> viscous_scheme_names;

  /** Subsection Time: the end of the run and the time-step limits. */
  struct TimeParameters
  {
    double       end_time            = 1.0;
    double       cfl_coefficient     = 0.2;
    double       viscous_coefficient = 0.2;
    double       force_coefficient   = 0.25;
    double       elastic_coefficient = 0.5;
    double       maximum_speed       = 1e4;
    double       maximum_time_step   = 1.0;
    unsigned int maximum_steps       = 0;
    TimeScheme   scheme              = TimeScheme::verlet;
    /** The solvent viscous term; with an implicit scheme the viscous limit does not apply. */
    ViscousScheme viscous_scheme = ViscousScheme::explicit_euler;

    /** Declare the entries of subsection Time. */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check them; @p source names the input in messages. */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source);
  };
} // namespace veisph

#endif
