// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_simulation_problem_size_h
#define veisph_simulation_problem_size_h

#include <deal.II/base/mpi.h>

#include <veisph/boundary/geometry.h>

#include <functional>
#include <string>

namespace veisph
{
  /**
   * The number of particles the lattice of spacing @p dx will hold: the
   * fluid fraction of the polygon's bounding box (sampled at 10^4 points of
   * a fixed pattern, @p is_fluid deciding) times its lattice points.
   */
  double
  estimate_particle_count(const Geometry &geometry, const double dx,
                          const std::function<bool(const Point2 &)> &is_fluid);

  /**
   * Refuse, before anything is allocated, a case that cannot run (an
   * InputError naming 'Particle spacing', on every rank alike): a lattice of
   * more than 4e9 points (particle ids are 32-bit), or about
   * @p n_particles particles of @p n_properties fields each that need more
   * memory than this machine has available (MemAvailable of /proc/meminfo,
   * shared by the ranks on a node; about 1.8 kB per particle plus 40 B per
   * field, as measured at 10^6 particles). Collective.
   */
  void
  check_problem_size(const Geometry &geometry, const double dx, const double n_particles,
                     const unsigned int n_properties, const MPI_Comm comm, const std::string &source);
} // namespace veisph

#endif
