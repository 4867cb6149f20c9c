// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_simulation_free_surface_h
#define veisph_simulation_free_surface_h

#include <deal.II/base/mpi.h>

#include <veisph/boundary/candidates.h>
#include <veisph/core/real_particles.h>
#include <veisph/core/types.h>
#include <veisph/io/statistics_table.h>
#include <veisph/particles/particle_system.h>
#include <veisph/particles/property_layout.h>
#include <veisph/simulation/free_surface_parameters.h>
#include <veisph/sph/kernel.h>
#include <veisph/sph/neighbour_list.h>

#include <vector>

namespace veisph
{
  /**
   * The free surface of a scene that declares one ('Free surface/Enable').
   * Detection (method of the reference code): div r_i = -sum_j r_ij . V
   * grad W_ij over all neighbours (mirrors included, so walls do not look
   * like a surface; 2 in the bulk), the kernel sum C_i = V (sum_j W_ij +
   * W(0)) and the threshold beta_i = beta_0 + 0.5 max(C_i - 1, -0.2): i is
   * a surface particle if div r_i <= beta_i. The outward normal is
   * n_i = -h sum_j V grad W_ij, normalised (floored at 1e-8). Surface
   * particles get p = 0 as Dirichlet rows of the pressure Poisson equation
   * (PressureSolver::solve()), and only the tangential part of their
   * shifting displacement. The flag is a stored particle field
   * (free_surface, 0 or 1), written with the particles.
   */
  class FreeSurface
  {
  public:
    FreeSurface(const MPI_Comm comm, const FreeSurfaceParameters &parameters, const Kernel &kernel,
                const double volume);

    /** Declare the field free_surface (1 on surface particles). */
    void
    declare_fields(PropertyLayout &layout);

    /** The columns surface_particles (this step's count) and escapees (positions put back at walls). */
    void
    declare_statistics(StatisticsTable &statistics);

    /**
     * Flag the surface particles of this step from the neighbour list @p nl
     * over @p candidates; the flags of the ghosts come through
     * @p particles, and the owned ones are written into the free_surface
     * field of @p real. Collective.
     */
    void
    detect(const NeighbourList &nl, const CandidateSet &candidates, const ParticleSystem &particles,
           RealParticles &real, const unsigned int n_properties);

    /** Per real particle (owned, then ghosts) of the last detect(): 1 on the surface. */
    const std::vector<char> &
    flags() const
    {
      return flag;
    }

    /** Surface particles on all ranks at the last detect(). */
    unsigned int
    n_surface() const
    {
      return n_global_surface;
    }

    /**
     * Keep only the part of @p delta_r along the surface (normal to n_i) for the particles on the
     * surface and within one kernel support of it (a surface particle among their neighbours).
     */
    void
    restrict_shifting(std::vector<Vector2> &delta_r) const;

    /** This rank's positions put back at walls in this step (reflect_escapees()), for the statistics. */
    void
    set_escapees(const unsigned int n_local_escapees)
    {
      local_escapees = n_local_escapees;
    }

  private:
    MPI_Comm              communicator;
    FreeSurfaceParameters parameters;
    const Kernel         &kernel;
    double                volume;
    unsigned int          field = 0;
    std::vector<char>     flag;
    /** Outward unit normal of every owned particle. */
    std::vector<Vector2> normal;
    /** Per owned particle: 1 on the surface or within one kernel support of a surface particle. */
    std::vector<char>   near;
    std::vector<double> ghost_values;
    unsigned int        n_global_surface = 0;
    unsigned int        local_escapees   = 0;
  };
} // namespace veisph

#endif
