// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/utilities.h>

#include <veisph/core/input_error.h>
#include <veisph/simulation/problem_size.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace veisph
{
  namespace
  {
    /** MemAvailable of /proc/meminfo in bytes (0 if unknown). */
    double
    available_memory()
    {
      std::ifstream in("/proc/meminfo");
      std::string   key;
      double        kb;
      std::string   unit;
      while (in >> key >> kb >> unit)
        if (key == "MemAvailable:")
          return 1024 * kb;
      return 0;
    }

    /** @p bytes as "12.3 GB". */
    std::string
    bytes_text(const double bytes)
    {
      std::ostringstream out;
      out.precision(3);
      if (bytes >= 1e12)
        out << bytes / 1e12 << " TB";
      else if (bytes >= 1e9)
        out << bytes / 1e9 << " GB";
      else
        out << bytes / 1e6 << " MB";
      return out.str();
    }
  } // namespace



  double
  estimate_particle_count(const Geometry &geometry, const double dx,
                          const std::function<bool(const Point2 &)> &is_fluid)
  {
    const Point2       lo = geometry.lower(), hi = geometry.upper();
    const unsigned int n  = 100;
    unsigned int       in = 0;
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        {
          // a fixed, slightly irrational pattern: no alignment with the lattice
          const Point2 x(lo[0] + (i + 0.5 + 0.3 * std::sin(7.1 * j)) / n * (hi[0] - lo[0]),
                         lo[1] + (j + 0.5 + 0.3 * std::sin(5.3 * i)) / n * (hi[1] - lo[1]));
          in += is_fluid(x) ? 1 : 0;
        }
    const double lattice = std::ceil((hi[0] - lo[0]) / dx) * std::ceil((hi[1] - lo[1]) / dx);
    return lattice * in / double(n * n);
  }



  void
  check_problem_size(const Geometry &geometry, const double dx, const double n_particles,
                     const unsigned int n_properties, const MPI_Comm comm, const std::string &source)
  {
    const double lattice = std::ceil((geometry.upper()[0] - geometry.lower()[0]) / dx) *
                           std::ceil((geometry.upper()[1] - geometry.lower()[1]) / dx);
    if (!(lattice < 4e9))
      input_error(source, "Discretisation", "Particle spacing",
                  "the spacing " + number_to_string(dx) + " gives " + number_to_string(lattice) +
                    " lattice points in the bounding box of the geometry; particle ids are 32-bit, so at most 4e9 "
                    "are possible");
    // the ranks of one node share its memory
    MPI_Comm node;
    int      ierr = MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
    AssertThrowMPI(ierr);
    const unsigned int ranks_here = dealii::Utilities::MPI::n_mpi_processes(node);
    ierr                          = MPI_Comm_free(&node);
    AssertThrowMPI(ierr);
    const unsigned int n_ranks      = dealii::Utilities::MPI::n_mpi_processes(comm);
    const double       per_particle = 1800 + 40.0 * n_properties;
    const double       needed_here  = n_particles / n_ranks * ranks_here * per_particle;
    const double       available    = available_memory();
    const int          too_large    = available > 0 && needed_here > available ? 1 : 0;
    // the verdict of the most loaded node, on every rank
    const double worst_needed = dealii::Utilities::MPI::max(too_large ? needed_here : 0.0, comm);
    const double worst_free   = -dealii::Utilities::MPI::max(too_large ? -available : -1e300, comm);
    if (dealii::Utilities::MPI::max(too_large, comm) == 1)
      input_error(source, "Discretisation", "Particle spacing",
                  "the spacing " + number_to_string(dx) + " gives about " + number_to_string(std::round(n_particles)) +
                    " particles, which would need about " + bytes_text(worst_needed) +
                    " of memory on a node that has " + bytes_text(worst_free) +
                    " available; use a coarser spacing, more nodes, or 'Pair weight precision = single'");
  }
} // namespace veisph
