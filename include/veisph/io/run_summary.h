// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_io_run_summary_h
#define veisph_io_run_summary_h

#include <deal.II/base/mpi.h>

#include <veisph/core/real_particles.h>
#include <veisph/particles/property_layout.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  class TimerOutput;
}

namespace veisph
{
  /**
   * Order-independent 64-bit hash of the ids, positions and properties (in
   * layout order) of the owned particles of @p real on all ranks: the same
   * for the same particles in any order or partition. Collective.
   */
  std::uint64_t
  state_hash(const RealParticles &real, const unsigned int n_properties, const MPI_Comm comm);

  /**
   * One order-independent hash per named field ("position" first, then the
   * fields of @p layout sorted by name), each over the ids and that field's
   * values of all particles: the same whatever the order of the fields in
   * the layout or of the particles on the ranks. The bitwise check of code
   * changes (scripts/bitwise_check.py) compares these. Collective.
   */
  std::vector<std::pair<std::string, std::uint64_t>>
  field_hashes(const RealParticles &real, const PropertyLayout &layout, const MPI_Comm comm);

  /** What run_summary.csv reports besides the hashes and the memory. */
  struct RunSummary
  {
    unsigned int                                       steps          = 0;
    unsigned int                                       particles      = 0;
    double                                             wall_seconds   = 0;
    unsigned int                                       rebalances     = 0;
    double                                             load_imbalance = 1;
    std::uint64_t                                      state_hash     = 0;
    std::vector<std::pair<std::string, std::uint64_t>> field_hashes;
  };

  /**
   * Write run_summary.csv (ranks, steps, particles, wall time, hashes, peak
   * resident memory, rebalances, load imbalance) and timing.csv (one row per
   * TimerOutput section) into @p directory (rank 0). Collective: the peak
   * memory is reduced over the ranks.
   */
  void
  write_run_summary(const std::string &directory, const RunSummary &summary, const dealii::TimerOutput &timer,
                    const MPI_Comm comm);
} // namespace veisph

#endif
