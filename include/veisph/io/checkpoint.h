// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_io_checkpoint_h
#define veisph_io_checkpoint_h

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace veisph
{
  /**
   * Checkpoints on disk. A checkpoint is a directory
   * OUTPUT/checkpoints/step-NNNNNNNNN holding the particles and mesh
   * (ParticleSystem::save(), files "particles*") and state.txt, the scalar
   * run state below. It is written as step-NNNNNNNNN.tmp and renamed when
   * complete, so a directory without the suffix is always complete.
   */
  namespace checkpoint
  {
    /** The scalar state of a run that the particles do not carry. */
    struct State
    {
      unsigned int n_ranks        = 0;
      unsigned int step           = 0;
      double       time           = 0;
      double       last_dt        = 0;
      unsigned int output_counter = 0;
      /** Step of the last particle output (to avoid writing it twice). */
      unsigned int last_output_step     = 0;
      double       next_output_time     = 0;
      double       max_linf_error       = 0;
      unsigned int n_structure_rebuilds = 0;
      double       wall_seconds         = 0;
      /** Sizes of statistics.csv and errors.csv when the checkpoint was written. */
      std::uintmax_t statistics_bytes = 0;
      std::uintmax_t errors_bytes     = 0;
      unsigned int   n_particles      = 0;
      double         particle_spacing = 0;
      /** Names of the per-particle fields and their number of components. */
      std::vector<std::pair<std::string, unsigned int>> fields;
      /** (time, file) records of solution.pvd. */
      std::vector<std::pair<double, std::string>> pvd_records;
      /** Named scalars of the modules that keep a state between steps (e.g. the flow-rate control). */
      std::vector<std::pair<std::string, double>> scalars;

      /** The state as text (doubles in hexadecimal, so exactly). */
      std::string
      to_text() const;

      /** Parse to_text() output; @p origin names the file in error messages. */
      static State
      from_text(const std::string &text, const std::string &origin);
    };

    /** Directory name of the checkpoint of @p step under @p output_directory. */
    std::string
    directory_name(const std::string &output_directory, const unsigned int step);

    /**
     * The checkpoint to resume from, given by the user as @p path: a
     * checkpoint directory, or an output directory whose latest complete
     * checkpoint is taken. Throws with a message naming @p path if there is
     * none.
     */
    std::string
    resolve(const std::string &path);

    /** Remove all but the newest @p keep complete checkpoints, and stale .tmp ones. */
    void
    prune(const std::string &output_directory, const unsigned int keep);
  } // namespace checkpoint
} // namespace veisph

#endif
