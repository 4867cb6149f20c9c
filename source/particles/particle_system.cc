// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <veisph/core/input_error.h>
#include <veisph/core/run_failure.h>

#include "particle_system_implementation.h"

#include <algorithm>
#include <cmath>

namespace veisph
{
  using namespace dealii;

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

    const unsigned int        m_min = static_cast<unsigned int>(std::ceil(support / spacing - 1e-9));
    Point2                    lo, hi;
    std::vector<unsigned int> repetitions(dim);
    for (unsigned int d = 0; d < dim; ++d)
      {
        const double extent = geometry.upper()[d] - geometry.lower()[d];
        if (geometry.is_periodic(d))
          {
            const double       ratio = extent / spacing;
            const unsigned int n     = static_cast<unsigned int>(std::round(ratio));
            if (!(std::abs(ratio - n) < 1e-8 * std::max(1.0, ratio)))
              input_error(source, "Discretisation", "Particle spacing",
                          "the spacing " + std::to_string(spacing) + " must divide the periodic length " +
                            std::to_string(extent) + " a whole number of times");
            unsigned int m = cell_width_factor;
            if (m == 0)
              m = smallest_divisor_at_least(n, m_min);
            if (!(m != 0 && m >= m_min && n % m == 0))
              input_error(
                source, "Discretisation", "Cell width factor",
                "the background cell width m*dx must be at least the kernel support (m >= " + std::to_string(m_min) +
                  ") and divide the " + std::to_string(n) + " particle spacings of the periodic length" +
                  (cell_width_factor == 0 ? std::string(" (no such m exists; change the spacing)") : std::string("")));
            impl->cell_width[d] = m * spacing;
            repetitions[d]      = n / m;
            lo[d]               = geometry.lower()[d];
            hi[d]               = geometry.upper()[d];
          }
        else
          {
            const unsigned int m = cell_width_factor == 0 ? m_min : cell_width_factor;
            if (!(m >= m_min))
              input_error(source, "Discretisation", "Cell width factor",
                          "the background cell width m*dx must be at least the kernel support, so m >= " +
                            std::to_string(m_min));
            const double w             = m * spacing;
            impl->cell_width[d]        = w;
            const unsigned int n_inner = static_cast<unsigned int>(std::ceil(extent / w - 1e-9));
            repetitions[d]             = n_inner + 2;
            lo[d]                      = geometry.lower()[d] - w;
            hi[d]                      = lo[d] + repetitions[d] * w;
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
      [this](const Particles::ParticleIterator<dim> &, const typename Triangulation<dim>::active_cell_iterator &) {
        ++impl->lost;
      });
  }



  ParticleSystem::~ParticleSystem() = default;



  std::size_t
  ParticleSystem::create_lattice(const std::function<bool(const Point2 &)> &is_fluid,
                                 const std::function<bool(const Point2 &)> &in_domain)
  {
    std::size_t        n_empty = 0;
    const Geometry    &g       = *impl->geometry;
    const double       dx      = impl->spacing;
    const Point2       x0      = g.lower();
    const unsigned int nx      = static_cast<unsigned int>(std::ceil((g.upper()[0] - x0[0]) / dx - 1e-9));
    const unsigned int ny      = static_cast<unsigned int>(std::ceil((g.upper()[1] - x0[1]) / dx - 1e-9));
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
                    {
                      // (evaluated only where there is no fluid: nothing for a domain filled with fluid)
                      if (in_domain && in_domain(p))
                        ++n_empty;
                      continue;
                    }
                  impl->layout.initialise(p, props.data());
                  const Point2 ref = impl->mapping.transform_real_to_unit_cell(cell, p);
                  impl->handler->insert_particle(p, ref, i + static_cast<types::particle_index>(nx) * j, cell,
                                                 ArrayView<const double>(props));
                }
            }
        }
    impl->handler->update_cached_numbers();
    impl->expected_global = impl->handler->n_global_particles();
    return Utilities::MPI::sum(n_empty, impl->communicator);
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
    const auto connection =
      impl->triangulation.signals.weight.connect([this](const typename Triangulation<dim>::cell_iterator &cell,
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
    auto              &tria    = impl->triangulation;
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
    particles.n_local = n_local;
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
        const unsigned int  c = cell->active_cell_index();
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
          const std::vector<double>                                                      &data) {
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
          const std::vector<double>                                                      &data) {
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
            std::copy(properties.begin() + std::size_t(k) * n_props, properties.begin() + std::size_t(k + 1) * n_props,
                      props.begin());
            ++k;
          }
    AssertThrow(k == impl->n_local, ExcMessage("scatter() called with a stale particle order."));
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
