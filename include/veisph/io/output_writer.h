// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_io_output_writer_h
#define veisph_io_output_writer_h

#include <veisph/io/output_parameters.h>

#include <string>
#include <utility>
#include <vector>

namespace veisph
{
  class ParticleSystem;

  /**
   * The particle output of a run: at every output time the particles as
   * solution-NNNNN.pvtu (+ one .vtu per rank), listed in solution.pvd, or as
   * solution-NNNNN.h5, listed in solution.xdmf ('Output/Particle format').
   * The list of (time, file) records is part of a checkpoint, so that a
   * resumed run rewrites the index with every output.
   */
  class OutputWriter
  {
  public:
    explicit OutputWriter(const OutputParameters &parameters);

    /**
     * Write the particles as output number @p counter at @p time (if
     * 'Write particles' is on) and rewrite the index (rank 0). Collective.
     */
    void
    write(const ParticleSystem &particles, const double time, const unsigned int counter, const bool is_root);

    /** (time, file) of every output written. */
    std::vector<std::pair<double, std::string>> records;

  private:
    OutputParameters parameters;
  };
} // namespace veisph

#endif
