// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

// The private state of ParticleSystem, shared by its source files
// (particle_system.cc, particle_snapshot.cc, particle_output.cc,
// particle_storage.cc). Not installed: include it from those files only.

#ifndef veisph_particles_particle_system_implementation_h
#define veisph_particles_particle_system_implementation_h

#include <deal.II/distributed/tria.h>

#include <deal.II/fe/mapping_cartesian.h>

#include <deal.II/particles/particle_handler.h>

#include <veisph/particles/particle_system.h>

#include <memory>
#include <vector>

namespace veisph
{
  using namespace dealii;

  struct ParticleSystem::Implementation
  {
    Implementation(const MPI_Comm comm)
      : communicator(comm)
      , triangulation(comm)
    {}

    MPI_Comm                                         communicator;
    parallel::distributed::Triangulation<dim>        triangulation;
    MappingCartesian<dim>                            mapping;
    std::unique_ptr<Particles::ParticleHandler<dim>> handler;
    const Geometry                                  *geometry = nullptr;
    PropertyLayout                                   layout;
    double                                           spacing = 0;
    Point2                                           mesh_lower;
    std::array<unsigned int, 2>                      cells{{0, 0}};
    std::array<double, 2>                            cell_width{{0, 0}};
    unsigned int                                     lost            = 0;
    unsigned int                                     expected_global = 0;

    /** First local index and count of each owned cell (by active cell index). */
    std::vector<unsigned int> owned_first, owned_count;
    /** First ghost slot (index into RealParticles) and count of each ghost cell. */
    std::vector<unsigned int> ghost_first, ghost_count;
    unsigned int              n_local = 0;
    /** Cell weights (by coarse cell id) of the last repartition; empty: none yet. */
    std::vector<unsigned int> partition_weights;
    /** Ghost count and halo traffic (mutable: update_ghosts() is const). */
    mutable ParticleSystem::GhostStatistics ghost_statistics;
  };
} // namespace veisph

#endif
