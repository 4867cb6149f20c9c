// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <veisph/core/hash.h>

#include "particle_system_implementation.h"

#include <algorithm>

namespace veisph
{
  using namespace dealii;

  namespace
  {
    /** Hash of one particle's id and properties (summed over particles: order-independent). */
    std::uint64_t
    particle_hash(const unsigned int id, const ArrayView<const double> &properties)
    {
      std::uint64_t h = hash_mix(id);
      for (const double p : properties)
        h = hash_mix(h ^ hash_bits(p));
      return h;
    }
  } // namespace



  std::uint64_t
  ParticleSystem::global_properties_hash() const
  {
    std::uint64_t sum = 0;
    for (const auto &particle : *impl->handler)
      sum += particle_hash(particle.get_id(), particle.get_properties());
    const unsigned int n_props = impl->layout.n_properties;
    for (unsigned int k = 0; k < impl->lost_id.size(); ++k)
      sum += particle_hash(impl->lost_id[k],
                           ArrayView<const double>(impl->lost_properties.data() + std::size_t(k) * n_props, n_props));
    std::uint64_t total = 0;
    const int     ierr  = MPI_Allreduce(&sum, &total, 1, MPI_UINT64_T, MPI_SUM, impl->communicator);
    AssertThrowMPI(ierr);
    return total;
  }



  void
  ParticleSystem::take_snapshot(ParticleSnapshot &snapshot)
  {
    const unsigned int n = impl->handler->n_locally_owned_particles();
    snapshot.cell.resize(n);
    snapshot.id.resize(n);
    snapshot.position.resize(n);
    unsigned int k = 0;
    for (const auto &cell : impl->triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &particle : impl->handler->particles_in_cell(cell))
          {
            snapshot.cell[k]     = cell->active_cell_index();
            snapshot.id[k]       = particle.get_id();
            snapshot.position[k] = particle.get_location();
            ++k;
          }
    AssertThrow(k == n, ExcInternalError());
    impl->lost_id.clear();
    impl->lost_properties.clear();
#ifdef DEBUG
    snapshot.properties_hash = global_properties_hash();
#endif
  }



  void
  ParticleSystem::restore_snapshot(const ParticleSnapshot &snapshot)
  {
#ifdef DEBUG
    Assert(global_properties_hash() == snapshot.properties_hash,
           ExcMessage("restore_snapshot(): the particles' properties changed since the snapshot; the step must "
                      "scatter new properties only after its last check that may fail."));
#endif
    const unsigned int n_snap = snapshot.id.size();
    // this rank's snapshot entries by id
    std::vector<unsigned int> by_id(n_snap);
    for (unsigned int k = 0; k < n_snap; ++k)
      by_id[k] = k;
    std::sort(by_id.begin(), by_id.end(),
              [&](const unsigned int a, const unsigned int b) { return snapshot.id[a] < snapshot.id[b]; });
    const auto find = [&](const unsigned int id) {
      const auto it = std::lower_bound(by_id.begin(), by_id.end(), id,
                                       [&](const unsigned int k, const unsigned int v) { return snapshot.id[k] < v; });
      return it != by_id.end() && snapshot.id[*it] == id ? *it : numbers::invalid_unsigned_int;
    };

    // the particles this rank holds: back to their snapshot positions, or
    // waiting for them from the rank they came from
    std::vector<char>                             placed(n_snap, 0);
    std::vector<Particles::ParticleIterator<dim>> arrived;
    for (auto particle = impl->handler->begin(); particle != impl->handler->end(); ++particle)
      {
        const unsigned int k = find(particle->get_id());
        if (k == numbers::invalid_unsigned_int)
          arrived.push_back(particle);
        else
          {
            particle->set_location(snapshot.position[k]);
            placed[k] = 1;
          }
      }
    // (the checks below are made collectively: a rank that threw alone
    // would leave the others waiting in the next exchange)
    unsigned int unknown = 0;
    for (const unsigned int id : impl->lost_id)
      {
        const unsigned int k = find(id);
        if (k == numbers::invalid_unsigned_int)
          ++unknown;
        else
          placed[k] = 1;
      }
    AssertThrow(Utilities::MPI::sum(unknown, impl->communicator) == 0,
                ExcMessage("restore_snapshot(): a particle lost on a rank is not in that rank's snapshot."));

    // the positions of particles that left this rank, to every rank (few: the step moved them one cell at most)
    std::vector<double> leaving;
    for (unsigned int k = 0; k < n_snap; ++k)
      if (!placed[k])
        {
          leaving.push_back(snapshot.id[k]);
          leaving.push_back(snapshot.position[k][0]);
          leaving.push_back(snapshot.position[k][1]);
        }
    const auto all = Utilities::MPI::all_gather(impl->communicator, leaving);
    if (!arrived.empty())
      {
        std::vector<std::pair<unsigned int, Point2>> moved;
        for (const auto &from_rank : all)
          for (std::size_t q = 0; q + 2 < from_rank.size(); q += 3)
            moved.emplace_back(static_cast<unsigned int>(from_rank[q]), Point2(from_rank[q + 1], from_rank[q + 2]));
        std::sort(moved.begin(), moved.end(), [](const auto &a, const auto &b) { return a.first < b.first; });
        for (auto &particle : arrived)
          {
            const unsigned int id = particle->get_id();
            const auto         it = std::lower_bound(moved.begin(), moved.end(), id,
                                                     [](const auto &entry, const unsigned int v) { return entry.first < v; });
            if (it != moved.end() && it->first == id)
              particle->set_location(it->second);
            else
              ++unknown;
          }
      }
    AssertThrow(Utilities::MPI::sum(unknown, impl->communicator) == 0,
                ExcMessage("restore_snapshot(): a particle that arrived on a rank is in no rank's snapshot."));

    // the lost particles, with the properties kept when they were lost
    if (!impl->lost_id.empty())
      {
        std::vector<typename Triangulation<dim>::active_cell_iterator> cells(impl->triangulation.n_active_cells());
        for (const auto &cell : impl->triangulation.active_cell_iterators())
          cells[cell->active_cell_index()] = cell;
        const unsigned int n_props = impl->layout.n_properties;
        for (unsigned int q = 0; q < impl->lost_id.size(); ++q)
          {
            const unsigned int k    = find(impl->lost_id[q]);
            const auto        &cell = cells[snapshot.cell[k]];
            const Point2       ref  = impl->mapping.transform_real_to_unit_cell(cell, snapshot.position[k]);
            impl->handler->insert_particle(
              snapshot.position[k], ref, impl->lost_id[q], cell,
              ArrayView<const double>(impl->lost_properties.data() + std::size_t(q) * n_props, n_props));
          }
        impl->lost_id.clear();
        impl->lost_properties.clear();
      }
    // (collective: on every rank, whether it re-inserted particles or not)
    impl->handler->update_cached_numbers();

    // re-bin: every particle is where it was, in its cell and on its rank of the step's start
    AssertThrow(sort_into_cells() == 0 && impl->handler->n_global_particles() == impl->expected_global,
                ExcMessage("restore_snapshot(): particles were lost while returning to the snapshot."));
  }
} // namespace veisph
