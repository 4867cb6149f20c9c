// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include "particle_system_implementation.h"

#include <algorithm>

namespace veisph
{
  using namespace dealii;

  void
  ParticleSystem::take_snapshot(ParticleSnapshot &snapshot) const
  {
    const unsigned int n       = impl->handler->n_locally_owned_particles();
    const unsigned int n_props = impl->layout.n_properties;
    snapshot.cell.resize(n);
    snapshot.id.resize(n);
    snapshot.position.resize(n);
    snapshot.properties.resize(std::size_t(n) * n_props);
    unsigned int k = 0;
    for (const auto &cell : impl->triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &particle : impl->handler->particles_in_cell(cell))
          {
            snapshot.cell[k]     = cell->active_cell_index();
            snapshot.id[k]       = particle.get_id();
            snapshot.position[k] = particle.get_location();
            const auto props     = particle.get_properties();
            std::copy(props.begin(), props.end(), snapshot.properties.begin() + std::size_t(k) * n_props);
            ++k;
          }
    AssertThrow(k == n, ExcInternalError());
  }



  void
  ParticleSystem::restore_snapshot(const ParticleSnapshot &snapshot)
  {
    // Rebuilt from the snapshot alone: whatever the failed step left in the
    // handler (particles moved, on other ranks, lost or deleted) is
    // discarded, and every rank inserts its own snapshot particles into the
    // cells they were in, in the same order. The mesh and its partition are
    // those of the snapshot (no repartition happens within a step), so no
    // particle changes rank and nothing is exchanged; nothing here can fail.
    const unsigned int n_props = impl->layout.n_properties;
    impl->handler->clear_particles();
    std::vector<typename Triangulation<dim>::active_cell_iterator> cells(impl->triangulation.n_active_cells());
    for (const auto &cell : impl->triangulation.active_cell_iterators())
      cells[cell->active_cell_index()] = cell;
    for (unsigned int k = 0; k < snapshot.id.size(); ++k)
      {
        const auto  &cell = cells[snapshot.cell[k]];
        const Point2 ref  = impl->mapping.transform_real_to_unit_cell(cell, snapshot.position[k]);
        impl->handler->insert_particle(snapshot.position[k], ref, snapshot.id[k], cell,
                                       ArrayView<const double>(snapshot.properties.data() + std::size_t(k) * n_props,
                                                               n_props));
      }
    // (collective)
    impl->handler->update_cached_numbers();
    impl->expected_global = impl->handler->n_global_particles();
  }



  void
  ParticleSystem::delete_particles(const std::function<bool(const unsigned int)> &select)
  {
    // without the handler's particle_lost signal: as deal.II drops a
    // particle in some cases, so that restore_snapshot() can be tested
    // against it
    std::vector<Particles::ParticleIterator<dim>> doomed;
    for (auto particle = impl->handler->begin(); particle != impl->handler->end(); ++particle)
      if (select(particle->get_id()))
        doomed.push_back(particle);
    impl->handler->remove_particles(doomed);
    impl->handler->update_cached_numbers();
  }
} // namespace veisph
