// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/utilities.h>

#include <veisph/core/files.h>
#include <veisph/io/checkpoint.h>
#include <veisph/io/checkpointer.h>
#include <veisph/io/output_writer.h>
#include <veisph/io/reference_errors.h>
#include <veisph/io/statistics_table.h>
#include <veisph/particles/particle_system.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace veisph
{
  using namespace dealii;

  Checkpointer::Checkpointer(const MPI_Comm comm, const CheckpointParameters &parameters,
                             const std::string &output_directory, const bool test_mode)
    : communicator(comm)
    , rank(Utilities::MPI::this_mpi_process(comm))
    , parameters(parameters)
    , directory(output_directory)
    , test_mode(test_mode)
  {}



  bool
  Checkpointer::due(const unsigned int step, const double clock_seconds) const
  {
    const auto &c   = parameters;
    bool        due = c.interval_steps > 0 && step % c.interval_steps == 0;
    if (c.interval_minutes > 0)
      {
        int by_clock = (rank == 0 && clock_seconds - last_checkpoint_wall >= 60 * c.interval_minutes) ? 1 : 0;
        by_clock     = Utilities::MPI::broadcast(communicator, by_clock, 0);
        due          = due || by_clock == 1;
      }
    return due;
  }



  void
  Checkpointer::write(Run &run, const Timer &wall_clock, const ConditionalOStream &pcout)
  {
    const RunState   &s          = run.state;
    const std::string final_name = checkpoint::directory_name(directory, s.step);
    const std::string tmp        = final_name + ".tmp";
    if (rank == 0)
      {
        std::filesystem::remove_all(tmp);
        std::filesystem::create_directories(tmp);
      }
    MPI_Barrier(communicator);
    run.particles.save(tmp + "/particles");
    MPI_Barrier(communicator);
    if (rank == 0)
      {
        checkpoint::State state;
        state.n_ranks              = Utilities::MPI::n_mpi_processes(communicator);
        state.step                 = s.step;
        state.time                 = s.time;
        state.last_dt              = s.last_dt;
        state.output_counter       = s.output_counter;
        state.last_output_step     = s.last_output_step;
        state.next_output_time     = s.next_output_time;
        state.max_linf_error       = run.errors.max_linf_error;
        state.n_structure_rebuilds = s.n_structure_rebuilds;
        state.wall_seconds         = s.wall_offset + wall_clock.wall_time();
        state.statistics_bytes     = run.statistics.bytes();
        state.errors_bytes         = run.errors.bytes();
        state.n_particles          = run.particles.n_global_particles();
        state.particle_spacing     = run.dx;
        state.fields               = run.layout.signature();
        state.pvd_records          = run.output.records;
        for (const auto &v : run.scalars)
          state.scalars.emplace_back(v.first, *v.second);
        write_atomically(tmp + "/state.txt", state.to_text());
        std::filesystem::copy_file(directory + "/used.prm", tmp + "/used.prm",
                                   std::filesystem::copy_options::overwrite_existing);
        // the rename is the commit point: a directory without .tmp is complete
        std::filesystem::remove_all(final_name);
        std::filesystem::rename(tmp, final_name);
        checkpoint::prune(directory, parameters.keep);
      }
    MPI_Barrier(communicator);
    last_checkpoint_step = s.step;
    last_checkpoint_wall = wall_clock.wall_time();
    if (!test_mode)
      pcout << "checkpoint written: " << final_name << std::endl;
  }



  void
  Checkpointer::restore_scalars(const checkpoint::State &state, const std::string &chosen, const std::string &source,
                                Run &run)
  {
    const auto names = [](const auto &list) {
      std::string out;
      for (const auto &v : list)
        out += (out.empty() ? "" : ", ") + v.first;
      return out.empty() ? std::string("none") : out;
    };
    AssertThrow(state.scalars.size() == run.scalars.size(),
                ExcMessage("Cannot resume from " + chosen + ": it stores the run state " + names(state.scalars) +
                           " but " + source + " needs " + names(run.scalars) +
                           " (e.g. a case with 'Flow rate control' and one without); resume with the case that "
                           "wrote it."));
    for (auto &v : run.scalars)
      {
        const auto found =
          std::find_if(state.scalars.begin(), state.scalars.end(), [&](const auto &w) { return w.first == v.first; });
        AssertThrow(found != state.scalars.end(),
                    ExcMessage("Cannot resume from " + chosen + ": it stores no " + v.first + " (it stores " +
                               names(state.scalars) + "); resume with the case that wrote it."));
        *v.second = found->second;
      }
  }



  void
  Checkpointer::resume(const std::string &path, const std::string &source, Run &run, const ConditionalOStream &pcout)
  {
    // rank 0 finds and reads the checkpoint and prepares the tables; every
    // rank receives the verdict, so an error is raised on all ranks alike
    std::string chosen, text, error;
    if (rank == 0)
      {
        try
          {
            chosen = checkpoint::resolve(path);
            std::ifstream     in(chosen + "/state.txt");
            std::stringstream buffer;
            buffer << in.rdbuf();
            text = buffer.str();
          }
        catch (const std::exception &e)
          {
            error = e.what();
          }
      }
    error = Utilities::MPI::broadcast(communicator, error, 0);
    AssertThrow(error.empty(), ExcMessage(error));
    chosen                        = Utilities::MPI::broadcast(communicator, chosen, 0);
    text                          = Utilities::MPI::broadcast(communicator, text, 0);
    const checkpoint::State state = checkpoint::State::from_text(text, chosen + "/state.txt");

    const auto fields   = run.layout.signature();
    const auto describe = [](const std::vector<std::pair<std::string, unsigned int>> &list) {
      std::string out;
      for (const auto &f : list)
        out += (out.empty() ? "" : ", ") + f.first + "(" + std::to_string(f.second) + ")";
      return out;
    };
    AssertThrow(fields == state.fields,
                ExcMessage("Cannot resume from " + chosen + ": it stores the particle fields " +
                           describe(state.fields) + " but " + source + " needs " + describe(fields) +
                           " (a different model, formulation or option set, e.g. 'Time/Scheme': Euler steps without "
                           "the wall-curvature correction store no pressure gradient); resume with the case that "
                           "wrote it."));
    AssertThrow(std::abs(state.particle_spacing - run.dx) <= 1e-12 * run.dx,
                ExcMessage("Cannot resume from " + chosen + ": it was written with 'Particle spacing' " +
                           std::to_string(state.particle_spacing) + ", but " + source + " has " +
                           std::to_string(run.dx) + " (subsection Discretisation)."));

    run.particles.load(chosen + "/particles");
    AssertThrow(run.particles.n_global_particles() == state.n_particles,
                ExcMessage("Cannot resume from " + chosen + ": it holds " +
                           std::to_string(run.particles.n_global_particles()) + " particles, its state says " +
                           std::to_string(state.n_particles) + "."));

    RunState &s               = run.state;
    s.time                    = state.time;
    s.step                    = state.step;
    s.last_dt                 = state.last_dt;
    s.output_counter          = state.output_counter;
    s.last_output_step        = state.last_output_step;
    s.next_output_time        = state.next_output_time;
    run.errors.max_linf_error = state.max_linf_error;
    s.n_structure_rebuilds    = state.n_structure_rebuilds;
    s.wall_offset             = state.wall_seconds;
    run.output.records        = state.pvd_records;
    restore_scalars(state, chosen, source, run);
    last_checkpoint_step = s.step;

    if (rank == 0)
      error = continue_tables(chosen, state.statistics_bytes, state.errors_bytes, run);
    error = Utilities::MPI::broadcast(communicator, error, 0);
    AssertThrow(error.empty(), ExcMessage(error));
    s.resumed = true;
    pcout << "  resumed from " << (test_mode ? std::filesystem::path(chosen).filename().string() : chosen) << ": step "
          << s.step << ", t = " << s.time << std::endl;
  }



  std::string
  Checkpointer::continue_tables(const std::string &chosen, const std::uintmax_t statistics_bytes,
                                const std::uintmax_t errors_bytes, Run &run) const
  {
    // statistics.csv and errors.csv continue from the rows of the checkpoint:
    // rows written after it (by the run that died) are cut off; when
    // resuming into another output directory the rows are copied over
    try
      {
        const std::filesystem::path source_dir     = std::filesystem::path(chosen).parent_path().parent_path();
        const auto                  continue_table = [&](const std::string &name, const std::uintmax_t bytes) {
          const std::filesystem::path target = std::filesystem::path(directory) / name;
          const std::filesystem::path source = source_dir / name;
          std::error_code             ec;
          if (std::filesystem::exists(target) && std::filesystem::exists(source) &&
              std::filesystem::equivalent(target, source, ec))
            {
              if (std::filesystem::file_size(target) < bytes)
                throw std::runtime_error(target.string() + " is shorter than when the checkpoint was written");
              std::filesystem::resize_file(target, bytes);
            }
          else
            {
              std::ifstream in(source, std::ios::binary);
              std::string   rows(bytes, '\0');
              if (!in.read(rows.data(), bytes))
                throw std::runtime_error("cannot read the first " + std::to_string(bytes) + " bytes of " +
                                                          source.string());
              write_atomically(target.string(), rows);
            }
        };
        continue_table("statistics.csv", statistics_bytes);
        run.statistics.append(directory + "/statistics.csv");
        if (run.errors.enabled())
          {
            if (errors_bytes > 0)
              {
                continue_table("errors.csv", errors_bytes);
                run.errors.append(directory + "/errors.csv");
              }
            else
              run.errors.create(directory + "/errors.csv");
          }
      }
    catch (const std::exception &e)
      {
        return std::string("Cannot resume from ") + chosen + ": " + e.what();
      }
    return "";
  }
} // namespace veisph
