// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_thermal_temperature_h
#define veisph_thermal_temperature_h

#include <deal.II/base/function_parser.h>
#include <deal.II/base/mpi.h>

#include <veisph/boundary/candidates.h>
#include <veisph/boundary/geometry.h>
#include <veisph/core/real_particles.h>
#include <veisph/core/types.h>
#include <veisph/io/statistics_table.h>
#include <veisph/particles/property_layout.h>
#include <veisph/sph/kernel.h>
#include <veisph/sph/neighbour_list.h>
#include <veisph/sph/surface_samples.h>
#include <veisph/thermal/temperature_parameters.h>

#include <memory>
#include <vector>

namespace veisph
{
  struct PhysicsParameters;

  /**
   * The temperature of a Boussinesq scene (subsection Temperature): the
   * field theta of every particle, its explicit update and the buoyancy
   * theta e_y of the momentum equation (a body force like f: added in the
   * projection, its divergence on the right-hand side of the PPE and its
   * normal component in the mirrors' pressure offsets). Per step (update(), at the
   * predicted positions of the step, from the step's start values):
   *
   * 1. theta of every candidate: periodic images copy it; a wall mirror of a
   *    patch with a fixed temperature theta_w gets 2 theta_w - theta (theta_w
   *    at the foot point on the wall), one of an adiabatic patch theta; a
   *    convex corner mirror (a double reflection) theta if both walls are
   *    alike, 2 theta_w(node) - theta if one of them is fixed; circle
   *    mirrors theta (adiabatic). Each mirror's pressure offset gets the
   *    buoyancy's share 0.5 (theta + theta_m) (y_m - y), so that the PPE's
   *    Neumann condition is dp/dn = (f + theta e_y) . n and a hydrostatic
   *    stratification stays at rest;
   * 2. theta^{n+1} = theta^n + dt kappa <lap theta^n> (+ <grad theta^n> . dr,
   *    the ALE term of the shifting), kappa = 1/sqrt(Ra Pr), with the
   *    Laplacian weights of the viscous term (NeighbourList::L);
   * 3. the heat flux of every fixed-temperature patch (heat_flux()).
   *
   * The class owns the scratch arrays of these steps.
   */
  class Temperature
  {
  public:
    /**
     * @param geometry the scene's boundary (kept by reference)
     * @param ale whether the ALE term of the shifting is added ('Physics/ALE
     *   velocity correction' with shifting)
     * @param kernel the kernel of the heat flux's fits (kept by reference)
     * @param volume the particle volume
     * @param dx the particle spacing (the heat flux's samples are dx/2 apart)
     */
    Temperature(const MPI_Comm comm, const TemperatureParameters &parameters, const PhysicsParameters &physics,
                const Geometry &geometry, const Kernel &kernel, const double volume, const bool ale, const double dx);

    /** Declare the field "temperature" (one component, 'Initial temperature'). */
    void
    declare_fields(PropertyLayout &layout);

    /**
     * Declare the columns of statistics.csv: heat_flux_<k> for every patch k
     * (1-based) with a fixed temperature (see heat_flux(); 0 in the row of
     * step 0, before any step) and max_temperature, min_temperature over the
     * owned particles of @p real (kept by reference: the simulation's
     * particles, read when a row is written).
     */
    void
    declare_statistics(StatisticsTable &statistics, const RealParticles &real) const;

    /** The thermal diffusivity kappa = 1/sqrt(Ra Pr). */
    double
    diffusivity() const
    {
      return kappa;
    }

    /** Offset of theta in a particle's properties. */
    unsigned int
    temperature_field() const
    {
      return temperature_offset;
    }

    /**
     * Advance theta of the owned particles from @p time by @p dt (see the
     * class documentation) and add the buoyancy to the mirrors' pressure
     * offsets in @p candidates. The neighbour lists must hold the viscous
     * term's Laplacian weights (NeighbourList::L). Stops the run
     * (RunFailure, collective) on a value that is not finite.
     */
    void
    update(const double dt, const double time, const unsigned int step, CandidateSet &candidates,
           const NeighbourList &neighbours, const std::vector<Vector2> &delta_r, RealParticles &real);

    /** theta^n of every real particle, from the last update(): the buoyancy theta^n e_y of the projection. */
    const std::vector<double> &
    start_temperature() const
    {
      return theta_start;
    }

    /**
     * <grad theta^n> of every owned particle, from the last update() (the
     * corrected gradient over the candidates of the mirror rules): its y
     * component is div (theta^n e_y), the buoyancy's part of the PPE's
     * right-hand side.
     */
    const std::vector<Vector2> &
    start_gradient() const
    {
      return grad_theta;
    }

    /**
     * The heat flux into the fluid through fixed-temperature patch @p k
     * (circle k - n_patches for k >= n_patches), per unit length, q_k = -(1/|patch|) integral of n . grad theta
     * (n the unit normal into the fluid; divide by sqrt(Ra Pr) for the
     * dimensional-form flux kappa n . grad theta), from the temperature at
     * the start of the last update(): the midpoint rule over samples dx/2
     * apart (SurfaceSamples), n . grad theta at each from the quadratic
     * least-squares fit over the fluid particles within the kernel support
     * that takes the wall temperature at the sample
     * (QuadraticFit::anchored_gradient), at the particles' positions of
     * that update (the step's predicted ones). The length is the whole
     * surface's: a sample with no fluid particle within reach (a wall above
     * a free surface) adds nothing. For a layer of depth H between walls
     * Delta theta apart, q H / Delta theta is the Nusselt number (+1 at the
     * hot and -1 at the cold wall for pure conduction).
     */
    double
    heat_flux(const unsigned int k) const;

  private:
    /** theta of every candidate and the mirrors' buoyancy pressure offsets. */
    void
    expand(const double time, CandidateSet &candidates, const RealParticles &real);

    /** The fixed wall temperature of patch @p k at @p x and @p time. */
    double
    wall_temperature(const unsigned int k, const Point2 &x, const double time) const;

    /** The heat flux of every fixed-temperature patch and circle (collective). */
    void
    measure_heat_flux(const double time, const RealParticles &real);

    MPI_Comm        communicator;
    const Geometry &geometry;
    const Kernel   &kernel;
    double          kappa;
    double          volume;
    bool            ale;
    /**
     * The initial temperature, and the temperature of each fixed patch,
     * then of each fixed circle (index n_patches + k; nullptr: adiabatic or periodic).
     */
    std::shared_ptr<dealii::FunctionParser<dim>>              initial;
    std::vector<std::shared_ptr<dealii::FunctionParser<dim>>> patch_temperature;

    const PropertyLayout *layout             = nullptr;
    unsigned int          temperature_offset = 0;

    /** The samples of the fixed-temperature patches and circles, and the index in patch_temperature of each. */
    SurfaceSamples            samples;
    std::vector<unsigned int> flux_surface;
    /** Per patch, then per circle: the heat flux (0 if not fixed). */
    std::vector<double> flux;

    std::vector<double>  theta_start, theta_cand, lap_theta;
    std::vector<Vector2> grad_theta;
  };
} // namespace veisph

#endif
