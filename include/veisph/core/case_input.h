// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_core_case_input_h
#define veisph_core_case_input_h

#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /**
   * Read a case into @p prm, whose entries are declared: the case file
   * @p file (with the files it includes), or, if @p file is empty, the text
   * @p text named @p source; then the overrides @p overrides
   * ("Subsection/Entry=value", applied in order).
   *
   * Every line is checked before deal.II sees it, so that a mistake is
   * reported as one InputError naming the file and line (or the --set
   * argument), the subsection and entry, the value given and what is
   * allowed, with "did you mean ..." for a misspelt entry or subsection
   * (the declared name nearest to it). It also records where each entry
   * was set, so that later checks of the values (input_error()) name the
   * line as well.
   */
  void
  read_case(dealii::ParameterHandler &prm, const std::string &file, const std::string &text, const std::string &source,
            const std::vector<std::string> &overrides);

  /**
   * The declared name nearest to @p name among @p candidates (by edit
   * distance, ignoring case), if it is near enough to be a misspelling;
   * empty otherwise.
   */
  std::string
  nearest_name(const std::string &name, const std::vector<std::string> &candidates);
} // namespace veisph

#endif
