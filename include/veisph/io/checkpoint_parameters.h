// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_io_checkpoint_parameters_h
#define veisph_io_checkpoint_parameters_h

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /** Subsection Checkpoint: when to write checkpoints, how many to keep, where to resume from. */
  struct CheckpointParameters
  {
    /** Steps between checkpoints (0: none by step count). */
    unsigned int interval_steps = 0;
    /** Wall-clock minutes between checkpoints (0: none by wall time). */
    double interval_minutes = 0;
    /** How many checkpoints to keep (the oldest is removed). */
    unsigned int keep = 2;
    /** Write a checkpoint when the run ends (normally or by a failure). */
    bool at_end = true;
    /** Checkpoint directory (or output directory) to resume from; empty: start afresh. */
    std::string resume;

    /** Whether checkpoints are written during the run (an interval > 0). */
    bool
    enabled() const
    {
      return interval_steps > 0 || interval_minutes > 0;
    }

    /** Declare the entries of subsection Checkpoint. */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read them (their patterns check them). */
    void
    parse(dealii::ParameterHandler &prm);
  };
} // namespace veisph

#endif
