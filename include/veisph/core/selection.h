// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_core_selection_h
#define veisph_core_selection_h

#include <deal.II/base/exceptions.h>

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace veisph
{
  /**
   * The names of the values of an enum that a parameter selects, in one
   * table: the pattern for Patterns::Selection, the parse of an entry into
   * the enum (once, when the case is read) and the name of a value for
   * messages and the run header. Nothing compares option strings after the
   * set-up; the rest of the code sees the enum.
   */
  template <typename Enum>
  class Selection
  {
  public:
    /** The (name, value) pairs, in the order the pattern lists them. */
    Selection(std::initializer_list<std::pair<std::string, Enum>> choices)
      : choices(choices)
    {}

    /** "name|name|...", for Patterns::Selection. */
    std::string
    pattern() const
    {
      std::string result;
      for (const auto &choice : choices)
        result += (result.empty() ? "" : "|") + choice.first;
      return result;
    }

    /** The value named @p name; throws with the allowed names otherwise. */
    Enum
    parse(const std::string &name) const
    {
      for (const auto &choice : choices)
        if (choice.first == name)
          return choice.second;
      AssertThrow(false, dealii::ExcMessage("Unknown selection <" + name + ">; allowed: " + pattern()));
      return choices.front().second;
    }

    /** The name of @p value. */
    const std::string &
    name(const Enum value) const
    {
      for (const auto &choice : choices)
        if (choice.second == value)
          return choice.first;
      AssertThrow(false, dealii::ExcInternalError());
      return choices.front().first;
    }

  private:
    std::vector<std::pair<std::string, Enum>> choices;
  };

  /** "double" (false) or "single" (true): the storage precision of weights. */
  inline const Selection<bool> single_precision_names{{"double", false}, {"single", true}};
} // namespace veisph

#endif
