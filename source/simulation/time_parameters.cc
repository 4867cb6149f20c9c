// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>

#include <veisph/core/input_error.h>
#include <veisph/simulation/time_parameters.h>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  const Selection<TimeScheme>    time_scheme_names{{"euler", TimeScheme::euler}, {"verlet", TimeScheme::verlet}};
  const Selection<ViscousScheme> viscous_scheme_names{{"explicit", ViscousScheme::explicit_euler},
                                                      {"implicit", ViscousScheme::backward_euler},
                                                      {"crank-nicolson", ViscousScheme::crank_nicolson}};



  void
  TimeParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Time");
    {
      prm.declare_entry("End time", "1.0", Patterns::Double(0),
                        "Simulated (dimensionless) time at which the run stops.");
      prm.declare_entry("CFL coefficient", "0.2", Patterns::Double(0),
                        "dt <= C h / max|u|. The reference code uses 0.4; veisph defaults to 0.2, because at 0.4 "
                        "Taylor-Green at dx = 1/50 (a CFL-limited step) developed a kinetic-energy burst.");
      prm.declare_entry("Viscous coefficient", "0.2", Patterns::Double(0),
                        "dt <= C h^2 / nu with the total kinematic viscosity nu = 1/Re.");
      prm.declare_entry("Force coefficient", "0.25", Patterns::Double(0), "dt <= C sqrt(h / max|f|).");
      prm.declare_entry("Maximum time step", "1.0", Patterns::Double(0), "Upper bound for dt.");
      prm.declare_entry("Maximum speed", "1e4", Patterns::Double(0),
                        "The run stops with a blow-up message (step and time named) when max|u| exceeds this "
                        "or is not finite; > 0.");
      prm.declare_entry("Elastic coefficient", "0.5", Patterns::Double(0),
                        "Viscoelastic scenes: dt <= C h / c_e with the elastic shear-wave speed "
                        "c_e = sqrt((1 - beta)/(Re Wi)).");
      prm.declare_entry("Maximum steps", "0", Patterns::Integer(0),
                        "Stop after this many steps (0: no limit; End time still applies).");
      prm.declare_entry("Scheme", "verlet", Patterns::Selection(time_scheme_names.pattern()),
                        "Time stepping of the projection. 'euler': the reference's first-order step, the "
                        "pressure gradient of the end of the step (its energy loss per step is dt^2 |grad p|^2, "
                        "a first-order error in the decay of vortices). 'verlet': velocity Verlet, the mean of "
                        "the pressure gradients of the step's start and end, and positions predicted with the "
                        "start's acceleration f - grad p (same cost; the stored pressure gradient takes 16 B per "
                        "copy of the properties, about 50 B per particle; the first step of a run is an 'euler' "
                        "step; the default). doc/design.md, 'Velocity-Verlet projection'.");
      prm.declare_entry("Viscous scheme", "explicit", Patterns::Selection(viscous_scheme_names.pattern()),
                        "The solvent viscous term of the prediction. 'explicit': nu lap u^n (forward Euler; dt <= "
                        "C_visc h^2/nu applies; the default). 'implicit': backward Euler, u* - dt nu lap u* = u^n + "
                        "dt (other forces), one vector Helmholtz system per step over both velocity components, "
                        "with the viscous Laplacian's weights and the mirrors' velocity maps (subsection Viscous "
                        "solver); the viscous limit is dropped, so the CFL, body-force and elastic-wave limits set "
                        "dt. 'crank-nicolson': the same system with dt/2 and the explicit half nu lap u^n/2 on the "
                        "right-hand side (second order in the viscous term, not damped for large dt nu/h^2). "
                        "doc/design.md, 'Implicit viscous step'.");
    }
    prm.leave_subsection();
  }



  void
  TimeParameters::parse(ParameterHandler &prm, const std::string &source)
  {
    prm.enter_subsection("Time");
    end_time            = prm.get_double("End time");
    cfl_coefficient     = prm.get_double("CFL coefficient");
    viscous_coefficient = prm.get_double("Viscous coefficient");
    force_coefficient   = prm.get_double("Force coefficient");
    maximum_time_step   = prm.get_double("Maximum time step");
    elastic_coefficient = prm.get_double("Elastic coefficient");
    maximum_speed       = prm.get_double("Maximum speed");
    maximum_steps       = prm.get_integer("Maximum steps");
    scheme              = time_scheme_names.parse(prm.get("Scheme"));
    viscous_scheme      = viscous_scheme_names.parse(prm.get("Viscous scheme"));
    prm.leave_subsection();
    require_positive(cfl_coefficient, source, "Time", "CFL coefficient");
    require_positive(viscous_coefficient, source, "Time", "Viscous coefficient");
    require_positive(force_coefficient, source, "Time", "Force coefficient");
    require_positive(maximum_time_step, source, "Time", "Maximum time step");
    require_positive(elastic_coefficient, source, "Time", "Elastic coefficient");
    require_positive(maximum_speed, source, "Time", "Maximum speed");
  }
} // namespace veisph
