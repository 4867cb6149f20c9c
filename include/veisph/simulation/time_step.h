// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_simulation_time_step_h
#define veisph_simulation_time_step_h

#include <deal.II/base/mpi.h>

#include <veisph/boundary/body_force.h>
#include <veisph/core/real_particles.h>
#include <veisph/simulation/time_parameters.h>

#include <string>
#include <utility>
#include <vector>

namespace veisph
{
  /** The time step of one step and its CFL limit. */
  struct TimeStep
  {
    double dt = 0;
    /** C_cfl h / max|u| ('Shifting/Diffusion = advective' scales with dt over this). */
    double cfl_bound = 0;
  };

  /**
   * The explicit time-step limits (subsection Time):
   * dt = min(C_cfl h / max|u|, C_visc h^2 / nu, C_f sqrt(h / max|f|),
   *          C_el h / c_e, C_visc h^2 / kappa, C_visc h^2 / kappa_T, dt_max),
   * with nu = 1/Re, c_e the elastic shear-wave speed of a viscoelastic
   * scene, kappa its conformation diffusivity and kappa_T = 1/sqrt(Ra Pr)
   * the thermal diffusivity of a scene with temperature, then clipped to land on
   * the next output time and the end time. With an implicit viscous scheme
   * ('Time/Viscous scheme') the viscous limit C_visc h^2 / nu is left out.
   */
  class TimeStepControl
  {
  public:
    /**
     * @param viscosity the total kinematic viscosity 1/Re
     * @param elastic_wave_speed c_e (0: a Newtonian scene, no elastic limit)
     * @param diffusivity the conformation diffusivity kappa (0: none)
     * @param thermal_diffusivity kappa_T (0: no temperature, no thermal limit)
     */
    TimeStepControl(const MPI_Comm comm, const TimeParameters &parameters, const double h, const double viscosity,
                    const double elastic_wave_speed, const double diffusivity, const double thermal_diffusivity = 0);

    /**
     * The step from @p time for the owned particles of @p real (velocity
     * at @p velocity_offset of the properties) and the body force. Throws a
     * RunFailure (on every rank) if max |u| is not finite or exceeds
     * 'Maximum speed'; @p step names the last completed step in that message.
     * Collective.
     */
    TimeStep
    compute(const RealParticles &real, const unsigned int n_properties, const unsigned int velocity_offset,
            BodyForce &force, const double time, const unsigned int step, const double next_output_time) const;

    /** One limit of the time step: its name and value. */
    struct Limit
    {
      std::string name;
      double      value;
    };

    /**
     * Every limit that applies at max |u| = @p max_speed and max |f| =
     * @p max_force, by increasing value: the first binds (before the
     * clipping to output times). The CFL limit is left out at rest.
     */
    std::vector<Limit>
    limits(const double max_speed, const double max_force) const;

    /**
     * One line for the run header: which limit binds at @p time and the
     * ratio of the next one to it, e.g. "viscous 3.76e-04 binds (CFL
     * 2.1x larger, ...)". Collective.
     */
    std::string
    describe_limits(const RealParticles &real, const unsigned int n_properties, const unsigned int velocity_offset,
                    BodyForce &force, const double time) const;

  private:
    /** The global max |u| and max |f| over the owned particles. Collective. */
    std::pair<double, double>
    max_speed_and_force(const RealParticles &real, const unsigned int n_properties, const unsigned int velocity_offset,
                        BodyForce &force, const double time) const;

    MPI_Comm       communicator;
    TimeParameters parameters;
    double         h;
    double         viscosity;
    double         elastic_wave_speed;
    double         diffusivity;
    double         thermal_diffusivity;
  };
} // namespace veisph

#endif
