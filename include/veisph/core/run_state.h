// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_core_run_state_h
#define veisph_core_run_state_h

#include <limits>

namespace veisph
{
  /** Where a run is: the scalar state a checkpoint stores beside the particles. */
  struct RunState
  {
    double time = 0;
    /** Completed steps. */
    unsigned int step = 0;
    /** The length of the last step. */
    double last_dt = 0;
    /** Outputs written so far. */
    unsigned int output_counter = 0;
    /** Step of the last particle output (none yet: the largest unsigned). */
    unsigned int last_output_step = std::numeric_limits<unsigned int>::max();
    double       next_output_time = 0;
    /** Steps in which the pressure matrix structure was rebuilt. */
    unsigned int n_structure_rebuilds = 0;
    /** Wall time of the run before a resume. */
    double wall_offset = 0;
    /** Whether the run continues from a checkpoint. */
    bool resumed = false;
  };
} // namespace veisph

#endif
