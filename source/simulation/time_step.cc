// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/utilities.h>

#include <veisph/core/run_failure.h>
#include <veisph/simulation/time_step.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace veisph
{
  TimeStepControl::TimeStepControl(const MPI_Comm comm, const TimeParameters &parameters, const double h,
                                   const double viscosity, const double elastic_wave_speed, const double diffusivity,
                                   const double thermal_diffusivity)
    : communicator(comm)
    , parameters(parameters)
    , h(h)
    , viscosity(viscosity)
    , elastic_wave_speed(elastic_wave_speed)
    , diffusivity(diffusivity)
    , thermal_diffusivity(thermal_diffusivity)
  {}



  std::pair<double, double>
  TimeStepControl::max_speed_and_force(const RealParticles &real, const unsigned int n_properties,
                                       const unsigned int velocity_offset, BodyForce &force, const double time) const
  {
    double umax = 0, fmax = 0;
    force.set_time(time);
    for (unsigned int i = 0; i < real.n_local; ++i)
      {
        const double *u = &real.properties[std::size_t(i) * n_properties + velocity_offset];
        umax            = std::max(umax, u[0] * u[0] + u[1] * u[1]);
        if (!force.is_constant())
          {
            const Vector2 f = force.value(real.position[i]);
            fmax            = std::max(fmax, f[0] * f[0] + f[1] * f[1]);
          }
      }
    if (force.is_constant())
      fmax = force.value(Point2()).norm_square();
    return {std::sqrt(dealii::Utilities::MPI::max(umax, communicator)),
            std::sqrt(dealii::Utilities::MPI::max(fmax, communicator))};
  }



  std::vector<TimeStepControl::Limit>
  TimeStepControl::limits(const double umax, const double fmax) const
  {
    const auto        &t = parameters;
    std::vector<Limit> result;
    // (an implicit viscous step is stable at any dt: no viscous limit)
    if (t.viscous_scheme == ViscousScheme::explicit_euler)
      result.push_back({"viscous", t.viscous_coefficient * h * h / viscosity});
    if (umax > 0)
      result.push_back({"CFL", t.cfl_coefficient * h / std::max(umax, 1e-10)});
    if (fmax > 0)
      result.push_back({"body force", t.force_coefficient * std::sqrt(h / fmax)});
    if (elastic_wave_speed > 0)
      {
        result.push_back({"elastic wave", t.elastic_coefficient * h / elastic_wave_speed});
        // the explicit conformation diffusion: the viscous limit with kappa
        if (diffusivity > 0)
          result.push_back({"conformation diffusion", t.viscous_coefficient * h * h / diffusivity});
      }
    // the explicit temperature diffusion
    if (thermal_diffusivity > 0)
      result.push_back({"thermal diffusion", t.viscous_coefficient * h * h / thermal_diffusivity});
    result.push_back({"'Maximum time step'", t.maximum_time_step});
    std::stable_sort(result.begin(), result.end(), [](const Limit &a, const Limit &b) { return a.value < b.value; });
    return result;
  }



  std::string
  TimeStepControl::describe_limits(const RealParticles &real, const unsigned int n_properties,
                                   const unsigned int velocity_offset, BodyForce &force, const double time) const
  {
    const auto [umax, fmax] = max_speed_and_force(real, n_properties, velocity_offset, force, time);
    const auto         all  = limits(umax, fmax);
    std::ostringstream line;
    line << std::setprecision(3) << all[0].name << " limit " << all[0].value << " binds";
    for (unsigned int k = 1; k < all.size(); ++k)
      line << (k == 1 ? " (" : ", ") << all[k].name << " " << all[k].value / all[0].value << "x larger";
    if (all.size() > 1)
      line << ")";
    if (umax == 0)
      line << "; the CFL limit applies once the fluid moves";
    return line.str();
  }



  TimeStep
  TimeStepControl::compute(const RealParticles &real, const unsigned int n_properties,
                           const unsigned int velocity_offset, BodyForce &force, const double time,
                           const unsigned int step, const double next_output_time) const
  {
    const auto [umax, fmax] = max_speed_and_force(real, n_properties, velocity_offset, force, time);
    const auto &t           = parameters;
    // umax is global: every rank decides alike
    if (!(std::isfinite(umax) && umax <= t.maximum_speed))
      throw RunFailure("Velocity blow-up: max |u| = " + std::to_string(umax) + " exceeds 'Maximum speed' (" +
                       std::to_string(t.maximum_speed) + ", subsection Time) after step " + std::to_string(step) +
                       ", t = " + std::to_string(time) + ".");
    TimeStep result;
    result.cfl_bound = t.cfl_coefficient * h / std::max(umax, 1e-10);
    double dt        = std::min(result.cfl_bound, limits(umax, fmax).front().value);
    // land exactly on output times and the end time
    const double next_stop = std::min(next_output_time, t.end_time);
    if (next_stop - time < dt * (1 + 1e-9))
      dt = next_stop - time;
    else if (next_stop - time < 2 * dt)
      dt = 0.5 * (next_stop - time);
    result.dt = dt;
    return result;
  }
} // namespace veisph
