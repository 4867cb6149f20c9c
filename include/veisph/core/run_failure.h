// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_core_run_failure_h
#define veisph_core_run_failure_h

#include <stdexcept>
#include <string>

namespace veisph
{
  /**
   * A failure of the simulated physics or numerics (blow-up, loss of positive
   * definiteness, PPE non-convergence, lost particles, a failed
   * verification) detected collectively: every rank throws it at the same
   * point with the same message. The run can therefore stop cleanly (final
   * output, checkpoint of the last good state, exit code 3) without
   * MPI_Abort. Errors seen by one rank only are ordinary exceptions and end
   * all ranks through MPI_Abort.
   */
  class RunFailure : public std::runtime_error
  {
  public:
    explicit RunFailure(const std::string &message)
      : std::runtime_error(message)
    {}
  };
} // namespace veisph

#endif
