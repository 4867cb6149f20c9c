// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/exceptions.h>

#include <veisph/core/input_error.h>

#include <cmath>

namespace veisph
{
  void
  input_error(const std::string &source, const std::string &subsection, const std::string &entry,
              const std::string &what)
  {
    throw dealii::ExcMessage("Invalid input in " + source + ", subsection '" + subsection + "', entry '" + entry +
                             "': " + what);
  }



  void
  require_positive(const double value, const std::string &source, const std::string &subsection,
                   const std::string &entry)
  {
    if (!(value > 0) || !std::isfinite(value))
      input_error(source, subsection, entry, "the value " + std::to_string(value) + " is not allowed; it must be > 0");
  }
} // namespace veisph
