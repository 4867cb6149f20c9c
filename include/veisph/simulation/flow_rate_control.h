// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_simulation_flow_rate_control_h
#define veisph_simulation_flow_rate_control_h

#include <deal.II/base/function_parser.h>
#include <deal.II/base/mpi.h>

#include <veisph/core/real_particles.h>
#include <veisph/core/types.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  class Geometry;
  class StatisticsTable;

  /**
   * Subsection 'Flow rate control': a uniform force g e_d, added to
   * 'Physics/Body force' and adjusted every step, that makes the mean
   * velocity along a periodic direction d follow a prescribed U(t).
   */
  struct FlowRateParameters
  {
    /** U(t) as an expression of t; empty: no control. */
    std::string mean_velocity;
    /** d: 0 = x, 1 = y. */
    unsigned int direction = 0;
    /** tau of the approach to U(t). */
    double relaxation_time = 0.1;

    bool
    enabled() const
    {
      return !mean_velocity.empty();
    }

    /** Declare the entries of subsection 'Flow rate control'. */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check them; @p source names the input in messages. */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source);
  };

  /**
   * The controller of 'Flow rate control'. The controlled quantity is the
   * mean velocity through the channel,
   *   U = sum_i V u_i . e_d / A,
   * A the area inside the domain boundary (fluid and obstacles): in a channel
   * periodic along d this is the flow rate per unit width, Q / W, also with
   * obstacles in it (whose particles carry no velocity).
   *
   * After each step the force of the next is
   *   g^{n+1} = D + (U(t^{n+1}) - U^{n+1}) / tau,   D = g^n - (U^{n+1} - U^n) / dt,
   * D being the retarding force of the last step (friction, obstacles) seen
   * as the part of g^n that did not accelerate the mean. If D stays as it
   * was, U approaches U(t) as exp(-t / tau) (tau = dt would be dead-beat).
   * The force enters every use of the body force (projection, mirror
   * pressures, the Verlet positions, the time-step limit), one step behind
   * the mean it answers.
   */
  class FlowRateControl
  {
  public:
    /**
     * Checks that direction d is periodic in @p geometry (else an input
     * error naming 'Direction'); @p volume is the particle volume V.
     */
    FlowRateControl(const MPI_Comm comm, const FlowRateParameters &parameters, const Geometry &geometry,
                    const double volume, const std::string &source);

    /** Measure U of @p real (collective) and keep it as U^n: the start of a new run. */
    void
    start(const RealParticles &real, const unsigned int n_properties, const unsigned int velocity_offset);

    /**
     * After a step of length @p dt to @p t_new: U^{n+1} from @p local_sum,
     * the sum of the controlled velocity component over the owned particles
     * (collective), and the force of the next step.
     */
    void
    update(const double local_sum, const double dt, const double t_new);

    /** The controlled direction d. */
    unsigned int
    direction() const
    {
      return parameters.direction;
    }

    /** The force g e_d of the next step. */
    Vector2
    force() const;

    /** Columns mean_velocity, target_mean_velocity and control_force of statistics.csv. */
    void
    declare_statistics(StatisticsTable &statistics);

    /** The controller's state, by name, for checkpoints. */
    std::vector<std::pair<std::string, double *>>
    checkpoint_scalars();

  private:
    double
    mean(const double local_sum) const;

    MPI_Comm                                     communicator;
    FlowRateParameters                           parameters;
    std::unique_ptr<dealii::FunctionParser<dim>> target;
    /** V / A. */
    double volume_per_area = 0;
    /** g of the next step, g of the last one (for statistics.csv), U^n and U(t^n). */
    double next_force = 0, last_force = 0, measured = 0, target_value = 0;
  };
} // namespace veisph

#endif
