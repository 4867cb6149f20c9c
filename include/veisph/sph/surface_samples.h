// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_sph_surface_samples_h
#define veisph_sph_surface_samples_h

#include <deal.II/base/mpi.h>

#include <veisph/boundary/geometry.h>
#include <veisph/core/types.h>
#include <veisph/sph/kernel.h>
#include <veisph/sph/quadratic_fit.h>

#include <functional>
#include <utility>
#include <vector>

namespace veisph
{
  /**
   * Sample points on circles and wall patches, at which fluid quantities
   * are fitted by a quadratic moving least-squares fit (QuadraticFit) over
   * the fluid particles within the kernel support of each sample: all lie
   * on the fluid side, so the fit is one-sided. Shared by the forces on
   * bodies and walls (SurfaceForces) and the wall heat flux (Temperature).
   *
   * A circle of radius R is sampled at n = max(16, ceil(2 pi R/(dx/2)))
   * points, the first at the angle pi/n from the x axis; a patch of length L
   * at n = max(4, ceil(L/(dx/2))) points, the midpoints of n equal pieces.
   * Each sample stands for the arc or piece of length ds around it, so a
   * surface integral is the midpoint rule sum_m f(x_m) ds.
   */
  class SurfaceSamples
  {
  public:
    /** A circle or a wall patch, sampled at n points ds apart. */
    struct Surface
    {
      bool         circle;
      unsigned int index;
      unsigned int n;
      double       ds;
    };

    /** A sample point: position, unit normal into the fluid, the wall's velocity there. */
    struct Sample
    {
      Point2  x;
      Vector2 normal;
      Vector2 wall_velocity;
    };

    /** No surface yet; @p dx is the particle spacing (the samples are dx/2 apart). */
    SurfaceSamples(const Geometry &geometry, const Kernel &kernel, const double dx);

    /** Sample circle @p k of the geometry. */
    void
    add_circle(const unsigned int k);

    /** Sample patch @p k of the geometry. */
    void
    add_patch(const unsigned int k);

    /** The surfaces, in the order they were added. */
    const std::vector<Surface> &
    surfaces() const
    {
      return list;
    }

    /** The index of the first sample of surface @p k; first(n_surfaces) is the number of samples. */
    unsigned int
    first(const unsigned int k) const
    {
      return offsets[k];
    }

    /** Sample @p m of surface @p k at time @p t (the walls' velocities). */
    Sample
    sample(const unsigned int k, const unsigned int m, const double t) const;

    /**
     * The sums of the fit @p fit at every sample (fit.stride() doubles per
     * sample, in the order of first()), over the @p n_local owned particles at
     * @p position with the weights W(|x - x_m|) @p volume and the quantities
     * that @p quantities writes for particle i, summed over the ranks of
     * @p comm. Periodic images count: a particle near a periodic side adds
     * to the samples near the other side. Collective.
     */
    std::vector<double>
    fit_sums(const MPI_Comm comm, const QuadraticFit &fit, const std::vector<Point2> &position,
             const unsigned int n_local, const double volume,
             const std::function<void(unsigned int, double *)> &quantities) const;

  private:
    /**
     * The samples of surface @p k that may lie within the support of a
     * particle at @p x: [lo, hi], wrapped mod n for circles; empty if lo > hi.
     */
    std::pair<int, int>
    sample_range(const unsigned int k, const Point2 &x) const;

    const Geometry           &geometry;
    const Kernel             &kernel;
    double                    dx;
    std::vector<Surface>      list;
    std::vector<unsigned int> offsets;
    /** The positions of all samples, in the order of first(). */
    std::vector<Point2> points;
  };
} // namespace veisph

#endif
