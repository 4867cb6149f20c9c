// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_io_checkpointer_h
#define veisph_io_checkpointer_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <veisph/core/run_state.h>
#include <veisph/io/checkpoint.h>
#include <veisph/io/checkpoint_parameters.h>

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace veisph
{
  class OutputWriter;
  class ParticleSystem;
  class ReferenceErrors;
  class StatisticsTable;
  struct PropertyLayout;

  /**
   * Writing checkpoints and resuming from them (doc/reliability.md). A
   * checkpoint holds the particles and mesh (ParticleSystem::save()), the
   * run state, the lengths of statistics.csv and errors.csv, the particle
   * fields of the scene, the output records and a copy of used.prm. A run
   * resumes only with the fields and the particle spacing it was written
   * with; its tables continue from the rows of the checkpoint.
   */
  class Checkpointer
  {
  public:
    /** What a checkpoint stores and a resume restores. */
    struct Run
    {
      RunState             &state;
      ParticleSystem       &particles;
      const PropertyLayout &layout;
      StatisticsTable      &statistics;
      ReferenceErrors      &errors;
      OutputWriter         &output;
      /** The particle spacing of the case. */
      double dx;
      /** Named scalars of the modules' state, written and restored by name. */
      std::vector<std::pair<std::string, double *>> scalars;
    };

    Checkpointer(const MPI_Comm comm, const CheckpointParameters &parameters, const std::string &output_directory,
                 const bool test_mode);

    /**
     * Whether a checkpoint is due after step @p step ('Interval steps', or
     * 'Interval minutes' since the last one by @p clock_seconds, the run's
     * wall clock; rank 0's clock decides). Collective.
     */
    bool
    due(const unsigned int step, const double clock_seconds) const;

    /**
     * Write the checkpoint of @p run as it is now. @p wall_clock is the
     * run's clock: the checkpoint records the run's wall time (resumes
     * included, state.wall_offset + the clock) when it has saved the
     * particles, and the interval of 'Interval minutes' counts from the end
     * of the write. Collective.
     */
    void
    write(Run &run, const dealii::Timer &wall_clock, const dealii::ConditionalOStream &pcout);

    /**
     * Resume @p run from the checkpoint at @p path (a checkpoint or an
     * output directory): check that it fits the case @p source, load the
     * particles, restore the run state and continue the tables. Collective;
     * the same error on every rank if it fails.
     */
    void
    resume(const std::string &path, const std::string &source, Run &run, const dealii::ConditionalOStream &pcout);

    /** The step of the last checkpoint written or resumed from (none: the largest unsigned). */
    unsigned int
    last_step() const
    {
      return last_checkpoint_step;
    }

    /** Start the interval clock: 'Interval minutes' counts from @p clock_seconds. */
    void
    restart_clock(const double clock_seconds)
    {
      last_checkpoint_wall = clock_seconds;
    }

  private:
    /** Continue statistics.csv and errors.csv from the checkpoint @p chosen (rank 0; returns an error or ""). */
    std::string
    continue_tables(const std::string &chosen, const std::uintmax_t statistics_bytes, const std::uintmax_t errors_bytes,
                    Run &run) const;

    /** Restore the named scalars of @p run from @p state (the checkpoint @p chosen); throws if they differ. */
    static void
    restore_scalars(const checkpoint::State &state, const std::string &chosen, const std::string &source, Run &run);

    MPI_Comm             communicator;
    unsigned int         rank;
    CheckpointParameters parameters;
    std::string          directory;
    bool                 test_mode;
    double               last_checkpoint_wall = 0;
    unsigned int         last_checkpoint_step = std::numeric_limits<unsigned int>::max();
  };
} // namespace veisph

#endif
