// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_core_input_error_h
#define veisph_core_input_error_h

#include <string>

namespace veisph
{
  /**
   * Throw the message of an invalid entry: "Invalid input in SOURCE,
   * subsection 'SUBSECTION', entry 'ENTRY': WHAT". Every check of a case
   * file reports through this, so that the user sees which file and entry
   * to change.
   */
  [[noreturn]] void
  input_error(const std::string &source, const std::string &subsection, const std::string &entry,
              const std::string &what);

  /** input_error() unless @p value is finite and > 0. */
  void
  require_positive(const double value, const std::string &source, const std::string &subsection,
                   const std::string &entry);
} // namespace veisph

#endif
