// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <veisph/core/files.h>
#include <veisph/core/hash.h>
#include <veisph/io/run_summary.h>

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace veisph
{
  using namespace dealii;

  std::uint64_t
  state_hash(const RealParticles &real, const unsigned int np, const MPI_Comm comm)
  {
    std::uint64_t sum = 0;
    for (unsigned int i = 0; i < real.n_local; ++i)
      {
        std::uint64_t h = hash_mix(real.id[i]);
        h               = hash_mix(h ^ hash_bits(real.position[i][0]));
        h               = hash_mix(h ^ hash_bits(real.position[i][1]));
        for (unsigned int q = 0; q < np; ++q)
          h = hash_mix(h ^ hash_bits(real.properties[std::size_t(i) * np + q]));
        sum += h; // order-independent
      }
    std::uint64_t total = 0;
    const int     ierr  = MPI_Allreduce(&sum, &total, 1, MPI_UINT64_T, MPI_SUM, comm);
    AssertThrowMPI(ierr);
    return total;
  }



  std::vector<std::pair<std::string, std::uint64_t>>
  field_hashes(const RealParticles &real, const PropertyLayout &layout, const MPI_Comm comm)
  {
    const unsigned int                                                         np = layout.n_properties;
    std::vector<std::pair<std::string, std::pair<unsigned int, unsigned int>>> fields; // name, (offset, components)
    for (const auto &f : layout.fields)
      fields.push_back({f.name, {f.offset, f.n_components}});
    std::sort(fields.begin(), fields.end());
    std::vector<std::uint64_t> sums(fields.size() + 1, 0);
    for (unsigned int i = 0; i < real.n_local; ++i)
      {
        const std::uint64_t id = hash_mix(real.id[i]);
        sums[0] += hash_mix(hash_mix(id ^ hash_bits(real.position[i][0])) ^ hash_bits(real.position[i][1]));
        for (unsigned int f = 0; f < fields.size(); ++f)
          {
            std::uint64_t h = id;
            for (unsigned int q = 0; q < fields[f].second.second; ++q)
              h = hash_mix(h ^ hash_bits(real.properties[std::size_t(i) * np + fields[f].second.first + q]));
            sums[f + 1] += h;
          }
      }
    std::vector<std::uint64_t> totals(sums.size());
    const int ierr = MPI_Allreduce(sums.data(), totals.data(), sums.size(), MPI_UINT64_T, MPI_SUM, comm);
    AssertThrowMPI(ierr);
    std::vector<std::pair<std::string, std::uint64_t>> result{{"position", totals[0]}};
    for (unsigned int f = 0; f < fields.size(); ++f)
      result.emplace_back(fields[f].first, totals[f + 1]);
    return result;
  }



  void
  write_run_summary(const std::string &directory, const RunSummary &s, const TimerOutput &timer, const MPI_Comm comm)
  {
    const auto wall  = timer.get_summary_data(TimerOutput::total_wall_time);
    const auto calls = timer.get_summary_data(TimerOutput::n_calls);
    // peak resident memory (VmHWM) of each rank, in bytes
    Utilities::System::MemoryStats stats;
    Utilities::System::get_memory_stats(stats);
    const double peak_rss     = 1024.0 * stats.VmHWM;
    const double peak_rss_sum = Utilities::MPI::sum(peak_rss, comm);
    const double peak_rss_max = Utilities::MPI::max(peak_rss, comm);
    if (Utilities::MPI::this_mpi_process(comm) != 0)
      return;
    std::ostringstream csv;
    csv << "section,calls,wall_seconds\n";
    for (const auto &entry : wall)
      csv << entry.first << ',' << calls.at(entry.first) << ',' << entry.second << '\n';
    std::ostringstream summary;
    summary << std::setprecision(12) << "quantity,value\n"
            << "ranks," << Utilities::MPI::n_mpi_processes(comm) << '\n'
            << "steps," << s.steps << '\n'
            << "particles," << s.particles << '\n'
            << "wall_seconds," << s.wall_seconds << '\n'
            << "state_hash," << std::hex << s.state_hash << std::dec << '\n';
    for (const auto &h : s.field_hashes)
      summary << "field_hash_" << h.first << ',' << std::hex << h.second << std::dec << '\n';
    summary << "peak_rss_bytes_sum_over_ranks," << peak_rss_sum << '\n'
            << "peak_rss_bytes_max_rank," << peak_rss_max << '\n'
            << "rebalances," << s.rebalances << '\n'
            << "load_imbalance," << s.load_imbalance << '\n';
    write_atomically(directory + "/run_summary.csv", summary.str());
    write_atomically(directory + "/timing.csv", csv.str());
  }
} // namespace veisph
