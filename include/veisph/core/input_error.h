// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_core_input_error_h
#define veisph_core_input_error_h

#include <stdexcept>
#include <string>

namespace veisph
{
  /**
   * A mistake in the input (case file, --set argument, command line): its
   * message is one short block for the user, without deal.II's exception
   * report. Every rank throws it alike, and main() reports it once and exits
   * with code 1.
   */
  class InputError : public std::runtime_error
  {
  public:
    explicit InputError(const std::string &message)
      : std::runtime_error(message)
    {}
  };

  /**
   * Throw the InputError of an invalid entry: "Invalid input in WHERE,
   * subsection 'SUBSECTION', entry 'ENTRY': WHAT", WHERE being the file and
   * line where the entry was set, the --set argument that set it, or
   * @p source if the entry kept its default (see remember_entry_location()).
   * Every check of a case reports through this, so that the user sees which
   * file and entry to change.
   */
  [[noreturn]] void
  input_error(const std::string &source, const std::string &subsection, const std::string &entry,
              const std::string &what);

  /** input_error() unless @p value is finite and > 0. */
  void
  require_positive(const double value, const std::string &source, const std::string &subsection,
                   const std::string &entry);

  /**
   * Record that the entry @p path ("Subsection/Entry", nested subsections
   * separated by '/') was set at @p where ("case.prm, line 8" or
   * "--set \"Subsection/Entry=value\""); a later record of the same entry
   * replaces it, as a later setting does.
   */
  void
  remember_entry_location(const std::string &path, const std::string &where);

  /** Where the entry @p path was set (see remember_entry_location()); empty if nowhere. */
  std::string
  entry_location(const std::string &path);

  /**
   * The message of @p e for the user: for a deal.II exception its
   * description without the report's boilerplate (file, line, violated
   * condition, stack trace), else what().
   */
  std::string
  plain_message(const std::exception &e);
} // namespace veisph

#endif
