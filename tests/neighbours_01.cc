// SPDX-License-Identifier: LGPL-2.1-or-later
// Checks the parallel neighbour search (ParticleSystem ghosts, mirrors, periodic images, NeighbourList) against a
// brute force over all particles of all ranks, their periodic copies and mirrors: periodic box, channel (exact and
// perturbed lattices), closed box (corners). The output, including a hash of the list order, is rank-independent.
// Also ParticleSystem::restore_snapshot() after a failed sort in which particles changed rank and one left the
// mesh: every particle must be back where it was, with its properties.

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <veisph/boundary/candidates.h>
#include <veisph/boundary/geometry.h>
#include <veisph/boundary/mirrors.h>
#include <veisph/core/run_failure.h>
#include <veisph/particles/particle_system.h>
#include <veisph/sph/kernel.h>
#include <veisph/sph/neighbour_list.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

using namespace veisph;

namespace
{
  const double dx      = 1.0 / 20;
  const double h       = 1.3 * dx;
  const double support = 3 * h; // quintic

  std::function<double(const Point2 &, const double)>
  constant_speed(const double v)
  {
    return [v](const Point2 &, const double) { return v; };
  }

  struct Case
  {
    std::string            name;
    std::vector<PatchType> types;
    std::vector<int>       partners;
    double                 perturbation;

    std::vector<Point2>
    nodes() const
    {
      return {Point2(0, 0), Point2(1, 0), Point2(1, 1), Point2(0, 1)};
    }
  };

  /** splitmix64: a deterministic pseudo-random number from the particle id, independent of the partition. */
  double
  uniform_from(std::uint64_t z)
  {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z = z ^ (z >> 31);
    return 2.0 * ((z >> 11) * (1.0 / 9007199254740992.0)) - 1.0; // in [-1, 1)
  }

  /** A neighbour as (source particle id, r = x_i - x_j). */
  using Pair = std::tuple<unsigned int, double, double>;

  /**
   * The brute-force neighbour set of x_i among all particles (id, position), their periodic copies and
   * wall / corner mirrors by the rules of mirrors.h, written for the unit square of the case.
   */
  std::vector<Pair>
  brute_force(const Case &c, const Point2 &xi, const std::vector<unsigned int> &ids, const std::vector<Point2> &xs)
  {
    const auto          nodes = c.nodes();
    const unsigned int  n     = nodes.size();
    const bool          px = c.types[1] == PatchType::periodic, py = c.types[0] == PatchType::periodic;
    std::vector<Pair>   result;
    std::vector<Point2> base;
    for (unsigned int q = 0; q < xs.size(); ++q)
      {
        base.clear();
        base.push_back(xs[q]);
        for (unsigned int k = 0; k < n; ++k)
          if (c.types[k] == PatchType::wall)
            {
              const Point2  a = nodes[k], b = nodes[(k + 1) % n];
              const Vector2 t = (b - a) / (b - a).norm();
              const Vector2 nn({-t[1], t[0]});
              const double  d = (xs[q] - a) * nn, along = (xs[q] - a) * t;
              if (d > 0 && d <= support && along >= 0 && along <= (b - a).norm())
                base.push_back(xs[q] - 2 * d * nn);
            }
        for (unsigned int k = 0; k < n; ++k)
          if (c.types[k] == PatchType::wall && c.types[(k + n - 1) % n] == PatchType::wall &&
              (xs[q] - nodes[k]).norm() <= support)
            base.emplace_back(2 * nodes[k][0] - xs[q][0], 2 * nodes[k][1] - xs[q][1]);
        for (const Point2 &b : base)
          for (int sx = (px ? -1 : 0); sx <= (px ? 1 : 0); ++sx)
            for (int sy = (py ? -1 : 0); sy <= (py ? 1 : 0); ++sy)
              {
                const Vector2 r    = xi - (b + Vector2({1.0 * sx, 1.0 * sy}));
                const double  dist = r.norm();
                if (dist > 0 && dist <= support)
                  result.emplace_back(ids[q], r[0], r[1]);
              }
      }
    return result;
  }

  bool
  same(std::vector<Pair> a, std::vector<Pair> b)
  {
    if (a.size() != b.size())
      return false;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    for (unsigned int k = 0; k < a.size(); ++k)
      if (std::get<0>(a[k]) != std::get<0>(b[k]) || std::abs(std::get<1>(a[k]) - std::get<1>(b[k])) > 1e-9 ||
          std::abs(std::get<2>(a[k]) - std::get<2>(b[k])) > 1e-9)
        return false;
    return true;
  }

  void
  run(const Case &c)
  {
    const MPI_Comm     comm = MPI_COMM_WORLD;
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
    std::vector<std::function<double(const Point2 &, const double)>> speeds(4, constant_speed(0));
    const Geometry geometry(c.nodes(), c.types, c.partners, speeds, {}, "test");
    const Kernel   kernel(Kernel::Type::quintic, h);

    PropertyLayout layout;
    layout.add("velocity", 2, true, [](const Point2 &x, double *p) {
      p[0] = x[0];
      p[1] = x[1];
    });
    ParticleSystem particles(comm, geometry, dx, support, 0, layout, "test");
    particles.create_lattice([&](const Point2 &x) { return geometry.in_fluid(x, 0.25 * dx); });
    particles.sort();
    RealParticles real;
    particles.gather(real);
    if (c.perturbation > 0)
      {
        std::vector<Point2> x(real.position.begin(), real.position.begin() + real.n_local);
        for (unsigned int i = 0; i < real.n_local; ++i)
          x[i] +=
            c.perturbation * dx *
            Vector2({uniform_from(2 * std::uint64_t(real.id[i])), uniform_from(2 * std::uint64_t(real.id[i]) + 1)});
        particles.scatter(x, real.properties);
        particles.sort();
        particles.gather(real);
      }

    // the library's neighbour lists, built as in Simulation::Implementation::advance() (phases 3 and 4)
    CandidateSet candidates;
    candidates.reset(real.position, real.id, real.n_local);
    mirrors::add_mirrors(
      geometry, support, 0.0,
      [](const Point2 &) {
        return Vector2({0.0, -1.0});
      },
      candidates);
    Point2 lo, hi;
    if (candidates.owned_bounding_box(support, lo, hi))
      mirrors::add_periodic_images(geometry, lo, hi, candidates);
    NeighbourList nl;
    nl.build(candidates, kernel, dx * dx);

    // all particles on every rank
    std::vector<double> mine;
    for (unsigned int i = 0; i < real.n_local; ++i)
      mine.insert(mine.end(), {double(real.id[i]), real.position[i][0], real.position[i][1]});
    const auto                all = dealii::Utilities::MPI::all_gather(comm, mine);
    std::vector<unsigned int> all_ids;
    std::vector<Point2>       all_x;
    for (const auto &v : all)
      for (unsigned int k = 0; k + 2 < v.size(); k += 3)
        {
          all_ids.push_back(static_cast<unsigned int>(v[k]));
          all_x.emplace_back(v[k + 1], v[k + 2]);
        }

    // compare particle by particle with the brute force; hash the order of each list (source ids and
    // offsets), which must not depend on the partition: the outputs for 1, 2, 3 ranks are identical
    unsigned int  mismatching = 0, wrong_ghosts = 0;
    unsigned int  min_n = std::numeric_limits<unsigned int>::max(), max_n = 0;
    std::uint64_t order_hash = 0;
    double        sum_W      = 0;
    for (unsigned int i = 0; i < real.n_local; ++i)
      {
        std::vector<Pair> library;
        std::uint64_t     hash = 1469598103934665603ull;
        for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
          {
            const unsigned int j  = nl.neighbour[k];
            const unsigned int id = real.id[candidates.source[j]];
            library.emplace_back(id, nl.offset(i, k)[0], nl.offset(i, k)[1]);
            for (const std::int64_t v :
                 {static_cast<std::int64_t>(id), static_cast<std::int64_t>(std::llround(nl.offset(i, k)[0] * 1e6)),
                  static_cast<std::int64_t>(std::llround(nl.offset(i, k)[1] * 1e6))})
              hash = (hash ^ std::uint64_t(v)) * 1099511628211ull;
            sum_W += dx * dx * nl.kernel_value(i, k);
          }
        order_hash += hash;
        const unsigned int m = nl.start[i + 1] - nl.start[i];
        min_n                = std::min(min_n, m);
        max_n                = std::max(max_n, m);
        if (!same(library, brute_force(c, real.position[i], all_ids, all_x)))
          ++mismatching;
      }
    // ghosts are particles of other ranks, each at most once
    {
      std::vector<unsigned int> owned(real.id.begin(), real.id.begin() + real.n_local);
      std::vector<unsigned int> ghosts(real.id.begin() + real.n_local, real.id.end());
      std::sort(owned.begin(), owned.end());
      std::sort(ghosts.begin(), ghosts.end());
      for (unsigned int k = 0; k < ghosts.size(); ++k)
        if ((k > 0 && ghosts[k] == ghosts[k - 1]) || std::binary_search(owned.begin(), owned.end(), ghosts[k]))
          ++wrong_ghosts;
    }

    using namespace dealii::Utilities::MPI;
    const unsigned long long n_pairs = sum(static_cast<unsigned long long>(nl.n_pairs()), comm);
    const unsigned int       n_part  = sum(real.n_local, comm);
    mismatching                      = sum(mismatching, comm);
    wrong_ghosts                     = sum(wrong_ghosts, comm);
    min_n                            = min(min_n, comm);
    max_n                            = max(max_n, comm);
    sum_W                            = sum(sum_W, comm);
    // the hash is summed modulo 2^64 over the particles: exchange as two 32-bit halves
    const unsigned long long hash_lo    = sum(static_cast<unsigned long long>(order_hash & 0xffffffffull), comm);
    const unsigned long long hash_hi    = sum(static_cast<unsigned long long>(order_hash >> 32), comm);
    const std::uint64_t      total_hash = hash_lo + (hash_hi << 32);

    if (rank == 0)
      {
        std::cout << "* " << c.name << std::endl
                  << "particles " << n_part << " (global " << particles.n_global_particles() << "), pairs " << n_pairs
                  << ", neighbours per particle min " << min_n << " max " << max_n << std::endl
                  << "mismatching particles " << mismatching << ", duplicate or owned ghosts " << wrong_ghosts
                  << std::endl
                  << "sum of V W over pairs " << std::fixed << std::setprecision(4) << sum_W << std::defaultfloat
                  << ", order hash " << (total_hash % 1000000007ull) << std::endl;
      }
  }


  /** (id, x, y, properties) of every particle of every rank, ordered by id. */
  std::vector<std::vector<double>>
  all_particles(ParticleSystem &particles, RealParticles &real)
  {
    particles.gather(real);
    const unsigned int  np = real.properties.size() / std::max(1u, real.size());
    std::vector<double> mine;
    for (unsigned int i = 0; i < real.n_local; ++i)
      {
        mine.insert(mine.end(), {double(real.id[i]), real.position[i][0], real.position[i][1]});
        mine.insert(mine.end(), real.properties.begin() + std::size_t(i) * np,
                    real.properties.begin() + std::size_t(i + 1) * np);
      }
    std::vector<std::vector<double>> rows;
    for (const auto &v : dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, mine))
      for (std::size_t k = 0; k + 3 + np <= v.size(); k += 3 + np)
        rows.emplace_back(v.begin() + k, v.begin() + k + 3 + np);
    std::sort(rows.begin(), rows.end());
    return rows;
  }



  void
  test_restore()
  {
    const MPI_Comm     comm = MPI_COMM_WORLD;
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
    std::vector<std::function<double(const Point2 &, const double)>> speeds(4, constant_speed(0));
    const Case                                                       c{
      "channel", {PatchType::wall, PatchType::periodic, PatchType::wall, PatchType::periodic}, {0, 4, 0, 2}, 0.0};
    const Geometry geometry(c.nodes(), c.types, c.partners, speeds, {}, "test");
    PropertyLayout layout;
    layout.add("velocity", 2, true, [](const Point2 &x, double *p) {
      p[0] = std::sin(7 * x[0]);
      p[1] = std::cos(5 * x[1]);
    });
    ParticleSystem particles(comm, geometry, dx, support, 0, layout, "test");
    particles.create_lattice([&](const Point2 &x) { return geometry.in_fluid(x, 0.25 * dx); });
    particles.sort();
    RealParticles real;
    const auto    before = all_particles(particles, real);

    // a step that moves every particle 0.6 dx along the channel (those near a
    // partition boundary change rank) and particle 0 out of the mesh
    ParticleSnapshot snapshot;
    particles.take_snapshot(snapshot);
    std::vector<unsigned int> owned_before(real.id.begin(), real.id.begin() + real.n_local);
    std::sort(owned_before.begin(), owned_before.end());
    std::vector<Point2> x(real.position.begin(), real.position.begin() + real.n_local);
    for (unsigned int i = 0; i < real.n_local; ++i)
      {
        x[i][0] += 0.6 * dx;
        if (real.id[i] == 0)
          x[i][1] = -5.0;
      }
    particles.scatter(x, std::vector<double>(real.properties.begin(),
                                             real.properties.begin() + std::size_t(real.n_local) * 2));
    bool failed = false;
    try
      {
        particles.sort();
      }
    catch (const RunFailure &)
      {
        failed = true;
      }
    const unsigned int lost       = particles.n_lost_particles();
    const unsigned int after_sort = particles.n_global_particles();
    unsigned int       arrived    = 0;
    {
      RealParticles moved;
      particles.gather(moved);
      for (unsigned int i = 0; i < moved.n_local; ++i)
        arrived += std::binary_search(owned_before.begin(), owned_before.end(), moved.id[i]) ? 0 : 1;
      arrived = dealii::Utilities::MPI::sum(arrived, comm);
    }
    particles.restore_snapshot(snapshot);
    const auto after = all_particles(particles, real);
    if (rank == 0)
      std::cout << "* restore_snapshot() after a failed sort" << std::endl
                << "sort failed: " << (failed ? "yes" : "no") << ", lost " << lost << ", particles after the sort "
                << after_sort << " of " << before.size() << ", changed rank " << (arrived > 0 ? "some" : "none")
                << std::endl
                << "after the restore: " << after.size()
                << " particles, ids, positions and properties as before: " << (after == before ? "yes" : "no")
                << std::endl;
  }
} // namespace



int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const PatchType                          wall = PatchType::wall, periodic = PatchType::periodic;
  try
    {
      run({"doubly periodic box, lattice", {periodic, periodic, periodic, periodic}, {3, 4, 1, 2}, 0.0});
      run({"doubly periodic box, perturbed lattice (0.2 dx)",
           {periodic, periodic, periodic, periodic},
           {3, 4, 1, 2},
           0.2});
      run({"channel y = 0, 1 periodic in x, lattice", {wall, periodic, wall, periodic}, {0, 4, 0, 2}, 0.0});
      run({"channel y = 0, 1 periodic in x, perturbed lattice (0.2 dx)",
           {wall, periodic, wall, periodic},
           {0, 4, 0, 2},
           0.2});
      run({"closed box of four walls, perturbed lattice (0.2 dx)", {wall, wall, wall, wall}, {0, 0, 0, 0}, 0.2});
      test_restore();
    }
  catch (const std::exception &e)
    {
      std::cout << "exception: " << e.what() << std::endl;
      return 1;
    }
  return 0;
}
