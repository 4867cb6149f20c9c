// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_simulation_surface_forces_h
#define veisph_simulation_surface_forces_h

#include <deal.II/base/mpi.h>

#include <veisph/boundary/geometry.h>
#include <veisph/core/real_particles.h>
#include <veisph/io/statistics_table.h>
#include <veisph/sph/kernel.h>
#include <veisph/sph/surface_samples.h>

#include <vector>

namespace veisph
{
  class PolymerStress;

  /**
   * The force and torque the fluid exerts on every circle, per unit depth:
   * F = oint sigma n ds and T = oint (x - c) x (sigma n) ds about its
   * centre c, n the normal from the body into the fluid, with the stress
   * sigma = -p I + eta_s (grad u + grad u^T) + tau_p in the units of the
   * momentum equation (eta_s = beta/Re, or 1/Re for a Newtonian fluid;
   * tau_p as PolymerStress::stress()).
   *
   * The surface is sampled at points half a particle spacing apart
   * (SurfaceSamples); at each the pressure, the velocity gradient and tau_p
   * come from a quadratic moving least-squares fit (QuadraticFit) over the
   * fluid particles within the kernel support, which all lie on the fluid
   * side. The integral is the midpoint rule over the samples.
   *
   * The velocity gradient is that of the fit which takes the wall's
   * velocity at the sample as its value there (QuadraticFit::anchored_gradient).
   *
   * Columns of statistics.csv per circle k (1-based): circleK_drag, _lift
   * (the x and y components of F) and circleK_torque, each also split into
   * _pressure, _solvent and (viscoelastic scenes) _polymer parts. With
   * @p wall_forces, the same for every wall patch K (1-based, in the order
   * of 'Patch types'): wallK_force_x, wallK_force_y and wallK_shear, the
   * component along the patch from node a to node b.
   */
  class SurfaceForces
  {
  public:
    /**
     * @param dx the particle spacing (the sample spacing is dx/2)
     * @param solvent_viscosity eta_s
     * @param polymer null for a Newtonian scene
     * @param wall_forces also the wall patches (else the circles only)
     */
    SurfaceForces(const MPI_Comm comm, const Geometry &geometry, const Kernel &kernel, const double volume,
                  const double dx, const unsigned int velocity_offset, const unsigned int pressure_offset,
                  const double solvent_viscosity, const PolymerStress *polymer, const bool wall_forces);

    /** Whether there is a surface to integrate over. */
    bool
    enabled() const
    {
      return !samples.surfaces().empty();
    }

    /** Add the columns of every circle. */
    void
    declare_statistics(StatisticsTable &statistics) const;

    /** Evaluate the forces of the owned particles of @p real at time @p t (the walls' velocities). Collective. */
    void
    compute(const RealParticles &real, const unsigned int n_properties, const double t);

  private:
    /** The parts: pressure, solvent, polymer. */
    static constexpr unsigned int n_parts = 3;

    /** Solve the fits of the summed @p sums at time @p t and integrate the tractions into result. */
    void
    integrate(const QuadraticFit &fit, const std::vector<double> &sums, const double t);

    /** Index in result of surface k, component (0 x, 1 y, 2 torque or shear) and part (n_parts: the sum). */
    static unsigned int
    index(const unsigned int k, const unsigned int component, const unsigned int part)
    {
      return (k * 3 + component) * (n_parts + 1) + part;
    }

    MPI_Comm             communicator;
    const Geometry      &geometry;
    const Kernel        &kernel;
    double               volume;
    unsigned int         velocity_offset, pressure_offset;
    double               solvent_viscosity;
    const PolymerStress *polymer;
    /** The circles, then (with wall forces) the wall patches. */
    SurfaceSamples      samples;
    std::vector<double> result;
  };
} // namespace veisph

#endif
