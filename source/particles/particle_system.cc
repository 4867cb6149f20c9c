// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/fe/mapping_cartesian.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <deal.II/particles/data_out.h>
#include <deal.II/particles/particle_handler.h>

#include <veisph/core/hash.h>
#include <veisph/particles/particle_system.h>
#include <veisph/core/run_failure.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace veisph
{
  using namespace dealii;

  unsigned int
  PropertyLayout::add(const std::string &name, const unsigned int n_components, const bool is_vector)
  {
    fields.push_back({name, n_components, is_vector, n_properties});
    n_properties += n_components;
    return fields.back().offset;
  }



  struct ParticleSystem::Implementation
  {
    Implementation(const MPI_Comm comm)
      : communicator(comm)
      , triangulation(comm)
    {}

    MPI_Comm                                  communicator;
    parallel::distributed::Triangulation<dim> triangulation;
    MappingCartesian<dim>                     mapping;
    std::unique_ptr<Particles::ParticleHandler<dim>> handler;
    const Geometry *                          geometry = nullptr;
    PropertyLayout                            layout;
    double                                    spacing = 0;
    Point2                                    mesh_lower;
    std::array<unsigned int, 2>               cells{{0, 0}};
    std::array<double, 2>                     cell_width{{0, 0}};
    unsigned int                              lost = 0;
    /** Ids and properties of the particles lost since the last take_snapshot(). */
    std::vector<unsigned int>                 lost_id;
    std::vector<double>                       lost_properties;
    unsigned int                              expected_global = 0;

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



  namespace
  {
    /** Smallest m >= m_min dividing n (0 if none up to n). */
    unsigned int
    smallest_divisor_at_least(const unsigned int n, const unsigned int m_min)
    {
      for (unsigned int m = std::max(1u, m_min); m <= n; ++m)
        if (n % m == 0)
          return m;
      return 0;
    }
  } // namespace



  ParticleSystem::ParticleSystem(const MPI_Comm comm, const Geometry &geometry, const double spacing,
                                 const double support, const unsigned int cell_width_factor,
                                 const PropertyLayout &layout, const std::string &source)
    : impl(std::make_unique<Implementation>(comm))
  {
    impl->geometry = &geometry;
    impl->layout   = layout;
    impl->spacing  = spacing;

    const unsigned int m_min = static_cast<unsigned int>(std::ceil(support / spacing - 1e-9));
    Point2             lo, hi;
    std::vector<unsigned int> repetitions(dim);
    for (unsigned int d = 0; d < dim; ++d)
      {
        const double extent = geometry.upper()[d] - geometry.lower()[d];
        if (geometry.is_periodic(d))
          {
            const double       ratio = extent / spacing;
            const unsigned int n     = static_cast<unsigned int>(std::round(ratio));
            AssertThrow(std::abs(ratio - n) < 1e-8 * std::max(1.0, ratio),
                        ExcMessage("Invalid input in " + source +
                                   ", subsection 'Discretisation', entry 'Particle spacing': the spacing " +
                                   std::to_string(spacing) + " must divide the periodic length " +
                                   std::to_string(extent) + " a whole number of times"));
            unsigned int m = cell_width_factor;
            if (m == 0)
              m = smallest_divisor_at_least(n, m_min);
            AssertThrow(m != 0 && m >= m_min && n % m == 0,
                        ExcMessage("Invalid input in " + source +
                                   ", subsection 'Discretisation', entry 'Cell width factor': the background cell "
                                   "width m*dx must be at least the kernel support (m >= " +
                                   std::to_string(m_min) + ") and divide the " + std::to_string(n) +
                                   " particle spacings of the periodic length" +
                                   (cell_width_factor == 0 ? std::string(" (no such m exists; change the spacing)") :
                                                             std::string(""))));
            impl->cell_width[d] = m * spacing;
            repetitions[d]      = n / m;
            lo[d]               = geometry.lower()[d];
            hi[d]               = geometry.upper()[d];
          }
        else
          {
            const unsigned int m = cell_width_factor == 0 ? m_min : cell_width_factor;
            AssertThrow(m >= m_min,
                        ExcMessage("Invalid input in " + source +
                                   ", subsection 'Discretisation', entry 'Cell width factor': the background cell "
                                   "width m*dx must be at least the kernel support, so m >= " +
                                   std::to_string(m_min)));
            const double w      = m * spacing;
            impl->cell_width[d] = w;
            const unsigned int n_inner = static_cast<unsigned int>(std::ceil(extent / w - 1e-9));
            repetitions[d]            = n_inner + 2;
            lo[d]                     = geometry.lower()[d] - w;
            hi[d]                     = lo[d] + repetitions[d] * w;
          }
        impl->cells[d] = repetitions[d];
      }
    impl->mesh_lower = lo;
    GridGenerator::subdivided_hyper_rectangle(impl->triangulation, repetitions, lo, hi, /*colorize=*/true);
    std::vector<GridTools::PeriodicFacePair<typename parallel::distributed::Triangulation<dim>::cell_iterator>> pairs;
    for (unsigned int d = 0; d < dim; ++d)
      if (geometry.is_periodic(d))
        GridTools::collect_periodic_faces(impl->triangulation, 2 * d, 2 * d + 1, d, pairs);
    if (!pairs.empty())
      impl->triangulation.add_periodicity(pairs);

    make_handler();
  }



  void
  ParticleSystem::make_handler()
  {
    impl->handler = std::make_unique<Particles::ParticleHandler<dim>>();
    impl->handler->initialize(impl->triangulation, impl->mapping, impl->layout.n_properties);
    impl->handler->signals.particle_lost.connect(
      [this](const Particles::ParticleIterator<dim> &particle,
             const typename Triangulation<dim>::active_cell_iterator &) {
        ++impl->lost;
        // kept for restore_snapshot(): the handler deletes the particle
        impl->lost_id.push_back(particle->get_id());
        const auto props = particle->get_properties();
        impl->lost_properties.insert(impl->lost_properties.end(), props.begin(), props.end());
      });
  }



  void
  ParticleSystem::save(const std::string &file_base) const
  {
    impl->handler->prepare_for_serialization();
    impl->triangulation.save(file_base);
    // deal.II's load() partitions by cell count; the weights of the last
    // repartition let load() restore the partition the run had
    if (Utilities::MPI::this_mpi_process(impl->communicator) == 0 && !impl->partition_weights.empty())
      {
        std::ofstream out(file_base + ".partition");
        for (const unsigned int w : impl->partition_weights)
          out << w << '\n';
        AssertThrow(out.good(), ExcMessage("Cannot write " + file_base + ".partition"));
      }
  }



  void
  ParticleSystem::load(const std::string &file_base)
  {
    // deal.II loads into a triangulation that holds only the coarse mesh;
    // the handler is rebuilt so that it attaches to the loaded cells
    impl->handler.reset();
    impl->triangulation.load(file_base);
    make_handler();
    impl->handler->deserialize();
    impl->expected_global = impl->handler->n_global_particles();
    impl->partition_weights.clear();
    std::ifstream in(file_base + ".partition");
    if (in)
      {
        unsigned int w;
        while (in >> w)
          impl->partition_weights.push_back(w);
        AssertThrow(impl->partition_weights.size() == impl->triangulation.n_global_active_cells(),
                    ExcMessage("The checkpoint's " + file_base + ".partition does not match the mesh."));
        repartition();
      }
  }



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
    std::sort(by_id.begin(), by_id.end(), [&](const unsigned int a, const unsigned int b) {
      return snapshot.id[a] < snapshot.id[b];
    });
    const auto find = [&](const unsigned int id) {
      const auto it = std::lower_bound(by_id.begin(), by_id.end(), id, [&](const unsigned int k, const unsigned int v) {
        return snapshot.id[k] < v;
      });
      return it != by_id.end() && snapshot.id[*it] == id ? *it : numbers::invalid_unsigned_int;
    };

    // the particles this rank holds: back to their snapshot positions, or
    // waiting for them from the rank they came from
    std::vector<char>                            placed(n_snap, 0);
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
        std::sort(moved.begin(), moved.end(),
                  [](const auto &a, const auto &b) { return a.first < b.first; });
        for (auto &particle : arrived)
          {
            const unsigned int id = particle->get_id();
            const auto it = std::lower_bound(moved.begin(), moved.end(), id,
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
            const auto &       cell = cells[snapshot.cell[k]];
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



  ParticleSystem::~ParticleSystem() = default;



  void
  ParticleSystem::create_lattice(const std::function<bool(const Point2 &)> &       is_fluid,
                                 const std::function<void(const Point2 &, double *)> &initial)
  {
    const Geometry &g   = *impl->geometry;
    const double    dx  = impl->spacing;
    const Point2    x0  = g.lower();
    const unsigned int nx = static_cast<unsigned int>(std::ceil((g.upper()[0] - x0[0]) / dx - 1e-9));
    const unsigned int ny = static_cast<unsigned int>(std::ceil((g.upper()[1] - x0[1]) / dx - 1e-9));
    AssertThrow(static_cast<double>(nx) * ny < 4.0e9, ExcMessage("Too many lattice points for 32-bit particle ids."));
    std::vector<double> props(impl->layout.n_properties);
    for (const auto &cell : impl->triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const Point2 c0 = cell->vertex(0), c1 = cell->vertex(3);
          const int    i0 = std::max(0, static_cast<int>(std::ceil((c0[0] - x0[0]) / dx - 0.5 - 1e-9)));
          const int    j0 = std::max(0, static_cast<int>(std::ceil((c0[1] - x0[1]) / dx - 0.5 - 1e-9)));
          for (int j = j0; j < static_cast<int>(ny); ++j)
            {
              const double y = x0[1] + (j + 0.5) * dx;
              if (y >= c1[1])
                break;
              for (int i = i0; i < static_cast<int>(nx); ++i)
                {
                  const double x = x0[0] + (i + 0.5) * dx;
                  if (x >= c1[0])
                    break;
                  const Point2 p(x, y);
                  if (!is_fluid(p))
                    continue;
                  initial(p, props.data());
                  const Point2 ref = impl->mapping.transform_real_to_unit_cell(cell, p);
                  impl->handler->insert_particle(p, ref, i + static_cast<types::particle_index>(nx) * j, cell,
                                                ArrayView<const double>(props));
                }
            }
        }
    impl->handler->update_cached_numbers();
    impl->expected_global = impl->handler->n_global_particles();
  }



  unsigned int
  ParticleSystem::n_global_particles() const
  {
    return impl->handler->n_global_particles();
  }



  unsigned int
  ParticleSystem::n_locally_owned_particles() const
  {
    return impl->handler->n_locally_owned_particles();
  }



  unsigned int
  ParticleSystem::sort_into_cells()
  {
    const unsigned int lost_before = impl->lost;
    impl->handler->sort_particles_into_subdomains_and_cells();
    return Utilities::MPI::sum(impl->lost - lost_before, impl->communicator);
  }



  void
  ParticleSystem::sort()
  {
    const unsigned int lost_now = sort_into_cells();
    const unsigned int n        = impl->handler->n_global_particles();
    // lost_now and n are global: every rank decides alike
    if (lost_now != 0 || n != impl->expected_global)
      throw RunFailure("Particles were lost while sorting into cells: " + std::to_string(lost_now) + " lost, " +
                       std::to_string(n) + " of " + std::to_string(impl->expected_global) +
                       " remain. A particle moved further than one background cell or left the mesh.");
  }



  double
  ParticleSystem::load_imbalance() const
  {
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(impl->communicator);
    const double       n       = impl->handler->n_locally_owned_particles();
    const double       most    = Utilities::MPI::max(n, impl->communicator);
    const double       total   = Utilities::MPI::sum(n, impl->communicator);
    return total > 0 ? most * n_ranks / total : 1.0;
  }



  void
  ParticleSystem::rebalance()
  {
    // Every cell weighs by its particles (an empty cell still costs its share
    // of the cell loops). The mesh is not refined, so every cell is a coarse
    // cell with a global index; the weights are kept for save().
    std::vector<unsigned int> weights(impl->triangulation.n_global_active_cells(), 0);
    for (const auto &cell : impl->triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        weights[cell->id().get_coarse_cell_id()] = 1 + 16 * impl->handler->n_particles_in_cell(cell);
    impl->partition_weights.resize(weights.size());
    const int ierr = MPI_Allreduce(weights.data(), impl->partition_weights.data(), static_cast<int>(weights.size()),
                                   MPI_UNSIGNED, MPI_SUM, impl->communicator);
    AssertThrowMPI(ierr);
    repartition();
  }



  void
  ParticleSystem::repartition()
  {
    // no cell is refined or coarsened here: every cell persists
    const auto connection = impl->triangulation.signals.weight.connect(
      [this](const typename Triangulation<dim>::cell_iterator &cell,
             const typename Triangulation<dim>::CellStatus) -> unsigned int {
        return impl->partition_weights[cell->id().get_coarse_cell_id()];
      });
    impl->handler->prepare_for_coarsening_and_refinement();
    impl->triangulation.repartition();
    impl->handler->unpack_after_coarsening_and_refinement();
    connection.disconnect();
    impl->handler->update_cached_numbers();
    AssertThrow(impl->handler->n_global_particles() == impl->expected_global,
                ExcMessage("rebalance(): particles were lost while repartitioning (" +
                           std::to_string(impl->handler->n_global_particles()) + " of " +
                           std::to_string(impl->expected_global) + ")."));
  }



  void
  ParticleSystem::gather(RealParticles &particles)
  {
    auto &             tria    = impl->triangulation;
    const unsigned int n_props = impl->layout.n_properties;
    const unsigned int n_cells = tria.n_active_cells();
    impl->owned_first.assign(n_cells, 0);
    impl->owned_count.assign(n_cells, 0);
    impl->ghost_first.assign(n_cells, 0);
    impl->ghost_count.assign(n_cells, 0);

    const unsigned int n_local = impl->handler->n_locally_owned_particles();
    unsigned int       offset  = 0;
    {
      const int ierr = MPI_Exscan(&n_local, &offset, 1, MPI_UNSIGNED, MPI_SUM, impl->communicator);
      AssertThrowMPI(ierr);
      if (Utilities::MPI::this_mpi_process(impl->communicator) == 0)
        offset = 0;
    }
    particles.n_local          = n_local;
    particles.position.resize(n_local);
    particles.id.resize(n_local);
    particles.row.resize(n_local);
    particles.properties.resize(static_cast<std::size_t>(n_local) * n_props);
    unsigned int k = 0;
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          impl->owned_first[cell->active_cell_index()] = k;
          for (const auto &particle : impl->handler->particles_in_cell(cell))
            {
              particles.position[k] = particle.get_location();
              particles.id[k]       = particle.get_id();
              const auto props      = particle.get_properties();
              std::copy(props.begin(), props.end(), particles.properties.begin() + std::size_t(k) * n_props);
              ++k;
            }
          impl->owned_count[cell->active_cell_index()] = k - impl->owned_first[cell->active_cell_index()];
        }
    AssertThrow(k == n_local, ExcInternalError());
    impl->n_local = n_local;

    // PPE rows in the order of particle ids: stable while particles stay on
    // this rank, so the pressure matrix keeps its structure from step to step
    // even when particles change cells
    {
      std::vector<unsigned int> order(n_local);
      for (unsigned int q = 0; q < n_local; ++q)
        order[q] = q;
      std::sort(order.begin(), order.end(),
                [&](const unsigned int a, const unsigned int b) { return particles.id[a] < particles.id[b]; });
      for (unsigned int r = 0; r < n_local; ++r)
        particles.row[order[r]] = offset + r;
    }

    // ghosts: one record per particle (id, row, x, y, properties), per ghost cell
    const unsigned int record = 4 + n_props;
    particles.n_ghost         = 0;
    impl->ghost_statistics    = GhostStatistics();
    GridTools::exchange_cell_data_to_ghosts<std::vector<double>, parallel::distributed::Triangulation<dim>>(
      tria,
      [&](const typename parallel::distributed::Triangulation<dim>::active_cell_iterator &cell)
        -> std_cxx17::optional<std::vector<double>> {
        const unsigned int c = cell->active_cell_index();
        std::vector<double> data;
        data.reserve(impl->owned_count[c] * record);
        for (unsigned int q = impl->owned_first[c]; q < impl->owned_first[c] + impl->owned_count[c]; ++q)
          {
            data.push_back(particles.id[q]);
            data.push_back(particles.row[q]);
            data.push_back(particles.position[q][0]);
            data.push_back(particles.position[q][1]);
            data.insert(data.end(), particles.properties.begin() + std::size_t(q) * n_props,
                        particles.properties.begin() + std::size_t(q + 1) * n_props);
          }
        impl->ghost_statistics.gather_bytes_sent += data.size() * sizeof(double);
        return data;
      },
      [&](const typename parallel::distributed::Triangulation<dim>::active_cell_iterator &cell,
          const std::vector<double> &                                                       data) {
        const unsigned int c = cell->active_cell_index();
        const unsigned int n = data.size() / record;
        impl->ghost_first[c] = particles.position.size();
        impl->ghost_count[c] = n;
        for (unsigned int q = 0; q < n; ++q)
          {
            const double *r = data.data() + std::size_t(q) * record;
            particles.id.push_back(static_cast<unsigned int>(r[0]));
            particles.row.push_back(static_cast<unsigned int>(r[1]));
            particles.position.emplace_back(r[2], r[3]);
            particles.properties.insert(particles.properties.end(), r + 4, r + 4 + n_props);
          }
        particles.n_ghost += n;
      });
    impl->ghost_statistics.n_ghost = particles.n_ghost;
  }



  void
  ParticleSystem::update_ghosts(double *values, const unsigned int n_components) const
  {
    GridTools::exchange_cell_data_to_ghosts<std::vector<double>, parallel::distributed::Triangulation<dim>>(
      impl->triangulation,
      [&](const typename parallel::distributed::Triangulation<dim>::active_cell_iterator &cell)
        -> std_cxx17::optional<std::vector<double>> {
        const unsigned int c = cell->active_cell_index();
        impl->ghost_statistics.update_bytes_sent += std::size_t(impl->owned_count[c]) * n_components * sizeof(double);
        return std::vector<double>(values + std::size_t(impl->owned_first[c]) * n_components,
                                   values + std::size_t(impl->owned_first[c] + impl->owned_count[c]) * n_components);
      },
      [&](const typename parallel::distributed::Triangulation<dim>::active_cell_iterator &cell,
          const std::vector<double> &                                                       data) {
        const unsigned int c = cell->active_cell_index();
        AssertThrow(data.size() == std::size_t(impl->ghost_count[c]) * n_components,
                    ExcMessage("Ghost update does not match the gathered ghost layout."));
        std::copy(data.begin(), data.end(), values + std::size_t(impl->ghost_first[c]) * n_components);
      });
  }



  void
  ParticleSystem::scatter(const std::vector<Point2> &positions, const std::vector<double> &properties)
  {
    const unsigned int n_props = impl->layout.n_properties;
    unsigned int       k       = 0;
    for (const auto &cell : impl->triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        for (auto &particle : impl->handler->particles_in_cell(cell))
          {
            Point2 x = positions[k];
            impl->geometry->wrap(x);
            particle.set_location(x);
            auto props = particle.get_properties();
            std::copy(properties.begin() + std::size_t(k) * n_props,
                      properties.begin() + std::size_t(k + 1) * n_props, props.begin());
            ++k;
          }
    AssertThrow(k == impl->n_local, ExcMessage("scatter() called with a stale particle order."));
  }



  std::string
  ParticleSystem::write_output(const std::string &directory, const unsigned int counter) const
  {
    std::vector<std::string>                                       names;
    std::vector<DataComponentInterpretation::DataComponentInterpretation> interpretation;
    for (const auto &field : impl->layout.fields)
      for (unsigned int c = 0; c < field.n_components; ++c)
        {
          names.push_back(field.name);
          if (field.is_vector)
            interpretation.push_back(DataComponentInterpretation::component_is_part_of_vector);
          else if (field.n_components == dim * dim)
            interpretation.push_back(DataComponentInterpretation::component_is_part_of_tensor);
          else
            {
              if (field.n_components > 1)
                names.back() = field.name + "_" + std::to_string(c);
              interpretation.push_back(DataComponentInterpretation::component_is_scalar);
            }
        }
    Particles::DataOut<dim> out;
    out.build_patches(*impl->handler, names, interpretation);

    // solution-NNNNN.R.vtu per rank and solution-NNNNN.pvtu, each written
    // under a temporary name and renamed, so a file is complete or absent
    const unsigned int rank    = Utilities::MPI::this_mpi_process(impl->communicator);
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(impl->communicator);
    const std::string  base    = "solution-" + Utilities::int_to_string(counter, 5);
    {
      const std::string name = directory + "/" + base + "." + Utilities::int_to_string(rank) + ".vtu";
      {
        std::ofstream file(name + ".tmp");
        out.write_vtu(file);
        AssertThrow(file.good(), ExcMessage("Could not write " + name));
      }
      std::filesystem::rename(name + ".tmp", name);
    }
    MPI_Barrier(impl->communicator);
    const std::string pvtu = base + ".pvtu";
    if (rank == 0)
      {
        std::vector<std::string> pieces;
        for (unsigned int r = 0; r < n_ranks; ++r)
          pieces.push_back(base + "." + Utilities::int_to_string(r) + ".vtu");
        {
          std::ofstream file(directory + "/" + pvtu + ".tmp");
          out.write_pvtu_record(file, pieces);
          AssertThrow(file.good(), ExcMessage("Could not write " + pvtu));
        }
        std::filesystem::rename(directory + "/" + pvtu + ".tmp", directory + "/" + pvtu);
      }
    return pvtu;
  }



  namespace
  {
    /** Output names of the particle fields for HDF5: vectors stay vectors, the rest become scalars. */
    void
    hdf5_field_names(const PropertyLayout &layout, std::vector<std::string> &names,
                     std::vector<DataComponentInterpretation::DataComponentInterpretation> &interpretation)
    {
      const char *tensor_suffix[] = {"_xx", "_xy", "_yx", "_yy"};
      for (const auto &field : layout.fields)
        for (unsigned int c = 0; c < field.n_components; ++c)
          if (field.is_vector)
            {
              names.push_back(field.name);
              interpretation.push_back(DataComponentInterpretation::component_is_part_of_vector);
            }
          else
            {
              names.push_back(field.n_components == 1 ? field.name :
                              field.n_components == dim * dim ? field.name + tensor_suffix[c] :
                                                               field.name + "_" + std::to_string(c));
              interpretation.push_back(DataComponentInterpretation::component_is_scalar);
            }
    }
  } // namespace



  std::string
  ParticleSystem::write_hdf5(const std::string &directory, const unsigned int counter) const
  {
    std::vector<std::string>                                              names;
    std::vector<DataComponentInterpretation::DataComponentInterpretation> interpretation;
    hdf5_field_names(impl->layout, names, interpretation);
    Particles::DataOut<dim> out;
    out.build_patches(*impl->handler, names, interpretation);
    DataOutBase::DataOutFilter filter(DataOutBase::DataOutFilterFlags(false, true));
    out.write_filtered_data(filter);

    // deal.II 9.4's parallel HDF5 writer fails on a rank without particles
    // (and the others hang): write on the sub-communicator of the ranks that have some
    const unsigned int rank = Utilities::MPI::this_mpi_process(impl->communicator);
    const bool         have = impl->handler->n_locally_owned_particles() > 0;
    MPI_Comm           writers;
    int ierr = MPI_Comm_split(impl->communicator, have ? 0 : MPI_UNDEFINED, rank, &writers);
    AssertThrowMPI(ierr);
    const std::string name = "solution-" + Utilities::int_to_string(counter, 5) + ".h5";
    const std::string path = directory + "/" + name;
    if (have)
      {
        out.write_hdf5_parallel(filter, path + ".tmp", writers);
        ierr = MPI_Comm_free(&writers);
        AssertThrowMPI(ierr);
      }
    MPI_Barrier(impl->communicator);
    if (rank == 0)
      std::filesystem::rename(path + ".tmp", path); // complete or absent
    return name;
  }



  void
  ParticleSystem::write_xdmf(const std::string &file, const std::vector<std::pair<double, std::string>> &records) const
  {
    // the entries are rebuilt from the records (so that a resumed run can
    // rewrite the index): one point "cell" per particle, the data sets as
    // DataOutFilter writes them (vectors with 3 components)
    std::vector<std::string>                                              names;
    std::vector<DataComponentInterpretation::DataComponentInterpretation> interpretation;
    hdf5_field_names(impl->layout, names, interpretation);
    const std::uint64_t    n = impl->expected_global;
    std::vector<XDMFEntry> entries;
    for (const auto &record : records)
      {
        XDMFEntry entry(record.second, record.second, record.first, n, n, 0, dim);
        entry.add_attribute("id", 1);
        for (unsigned int c = 0; c < names.size(); ++c)
          if (interpretation[c] == DataComponentInterpretation::component_is_scalar)
            entry.add_attribute(names[c], 1);
          else if (c == 0 || names[c - 1] != names[c])
            entry.add_attribute(names[c], 3);
        entries.push_back(entry);
      }
    Particles::DataOut<dim> out;
    out.write_xdmf_file(entries, file + ".tmp", MPI_COMM_SELF);
    std::filesystem::rename(file + ".tmp", file);
  }



  ParticleSystem::GhostStatistics
  ParticleSystem::ghost_statistics() const
  {
    return impl->ghost_statistics;
  }



  unsigned int
  ParticleSystem::n_lost_particles() const
  {
    return Utilities::MPI::sum(impl->lost, impl->communicator);
  }



  std::array<unsigned int, 2>
  ParticleSystem::n_cells() const
  {
    return impl->cells;
  }



  std::array<double, 2>
  ParticleSystem::cell_width() const
  {
    return impl->cell_width;
  }



  const MPI_Comm &
  ParticleSystem::get_communicator() const
  {
    return impl->communicator;
  }
} // namespace veisph
