// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <veisph/boundary/geometry.h>
#include <veisph/core/expression.h>
#include <veisph/core/input_error.h>
#include <veisph/io/statistics_table.h>
#include <veisph/simulation/flow_rate_control.h>

#include <cmath>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  FlowRateParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Flow rate control");
    {
      prm.declare_entry("Mean velocity", "", Patterns::Anything(),
                        "The mean velocity U(t) through a periodic channel, as an expression of t, which a uniform "
                        "force along 'Direction' (added to 'Physics/Body force' and adjusted every step) makes "
                        "the flow follow. U is the flow rate per unit width: sum V u / A, A the area inside the "
                        "domain boundary (obstacles included). Empty: no control.");
      prm.declare_entry("Direction", "x", Patterns::Selection("x|y"),
                        "The direction of the controlled mean velocity and of the force; it must be periodic.");
      prm.declare_entry("Relaxation time", "0.1", Patterns::Double(0),
                        "tau > 0: a deviation of the mean velocity from U(t) decays as exp(-t/tau) (a value "
                        "below the time step acts as the time step).");
    }
    prm.leave_subsection();
  }



  void
  FlowRateParameters::parse(ParameterHandler &prm, const std::string &source)
  {
    prm.enter_subsection("Flow rate control");
    mean_velocity   = prm.get("Mean velocity");
    direction       = prm.get("Direction") == "y" ? 1 : 0;
    relaxation_time = prm.get_double("Relaxation time");
    prm.leave_subsection();
    if (!enabled())
      return;
    check_expression(mean_velocity, 1, source, "Flow rate control", "Mean velocity");
    require_positive(relaxation_time, source, "Flow rate control", "Relaxation time");
  }



  FlowRateControl::FlowRateControl(const MPI_Comm comm, const FlowRateParameters &prm, const Geometry &geometry,
                                   const double volume, const std::string &source)
    : communicator(comm)
    , parameters(prm)
    , target(make_function(prm.mean_velocity, 1))
  {
    const unsigned int d = prm.direction;
    if (!geometry.is_periodic(d))
      input_error(source, "Flow rate control", "Direction",
                  std::string("the domain is not periodic in ") + (d == 0 ? "x" : "y") +
                    ": the mean velocity can only be controlled along a periodic direction (a pair of periodic "
                    "patches in 'Geometry/Patch types' whose translation is along it)");
    // the area inside the boundary polygon (shoelace; the fluid lies to the left of every patch)
    double area = 0;
    for (const auto &p : geometry.get_patches())
      area += 0.5 * (p.a[0] * p.b[1] - p.b[0] * p.a[1]);
    AssertThrow(area > 0, dealii::ExcMessage("Flow rate control: the domain polygon has no positive area."));
    volume_per_area = volume / area;
  }



  double
  FlowRateControl::mean(const double local_sum) const
  {
    return dealii::Utilities::MPI::sum(local_sum, communicator) * volume_per_area;
  }



  void
  FlowRateControl::start(const RealParticles &real, const unsigned int n_properties, const unsigned int velocity_offset)
  {
    double sum = 0;
    for (unsigned int i = 0; i < real.n_local; ++i)
      sum += real.properties[std::size_t(i) * n_properties + velocity_offset + parameters.direction];
    measured = mean(sum);
    target->set_time(0);
    target_value = target->value(Point2());
  }



  void
  FlowRateControl::update(const double local_sum, const double dt, const double t_new)
  {
    const double u_new = mean(local_sum);
    target->set_time(t_new);
    target_value        = target->value(Point2());
    const double tau    = std::max(parameters.relaxation_time, dt);
    const double retard = next_force - (u_new - measured) / dt;
    last_force          = next_force;
    next_force          = retard + (target_value - u_new) / tau;
    measured            = u_new;
  }



  Vector2
  FlowRateControl::force() const
  {
    Vector2 f;
    f[parameters.direction] = next_force;
    return f;
  }



  void
  FlowRateControl::declare_statistics(StatisticsTable &statistics)
  {
    statistics.add_column("mean_velocity", 10, [this]() { return measured; });
    statistics.add_column("target_mean_velocity", 10, [this]() { return target_value; });
    statistics.add_column("control_force", 10, [this]() { return last_force; });
  }



  std::vector<std::pair<std::string, double *>>
  FlowRateControl::checkpoint_scalars()
  {
    return {{"flow_rate_next_force", &next_force},
            {"flow_rate_last_force", &last_force},
            {"flow_rate_measured", &measured},
            {"flow_rate_target", &target_value}};
  }
} // namespace veisph
