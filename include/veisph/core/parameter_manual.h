// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_core_parameter_manual_h
#define veisph_core_parameter_manual_h

#include <ostream>
#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /**
   * What a value of an entry may be, in words, from the machine-readable
   * description of its deal.II pattern ("[Selection a|b ]" -> "one of: a,
   * b"; "[Double 0...MAX_DOUBLE (inclusive)]" -> "a number >= 0"; lists
   * with their separator). An unknown description is returned as it is.
   */
  std::string
  describe_pattern(const std::string &pattern_description);

  /**
   * Whether @p value matches the pattern of the machine-readable
   * @p pattern_description. Lists are split and checked here, element by
   * element (deal.II 9.4's Patterns::pattern_factory() rebuilds nested lists
   * wrongly); other patterns are rebuilt with pattern_factory().
   */
  bool
  matches_pattern(const std::string &pattern_description, const std::string &value);

  /** The layouts of print_manual(). */
  enum class ManualFormat
  {
    /** A case file with every entry at its default, documented in comments (--print-parameters). */
    prm,
    /** Markdown, one section per subsection (doc/parameters.md). */
    markdown
  };

  /**
   * Every entry declared in @p prm, by subsection: its default, what is
   * allowed (describe_pattern()) and its documentation.
   */
  void
  print_manual(const dealii::ParameterHandler &prm, std::ostream &out, const ManualFormat format);
} // namespace veisph

#endif
