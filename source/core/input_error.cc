// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <veisph/core/input_error.h>

#include <cmath>
#include <map>
#include <sstream>

namespace veisph
{
  namespace
  {
    /** Where each entry was set, by "Subsection/Entry". */
    std::map<std::string, std::string> &
    locations()
    {
      static std::map<std::string, std::string> where;
      return where;
    }
  } // namespace



  void
  remember_entry_location(const std::string &path, const std::string &where)
  {
    locations()[path] = where;
  }



  std::string
  entry_location(const std::string &path)
  {
    const auto it = locations().find(path);
    return it == locations().end() ? std::string() : it->second;
  }



  void
  input_error(const std::string &source, const std::string &subsection, const std::string &entry,
              const std::string &what)
  {
    const std::string where = entry_location(subsection + "/" + entry);
    throw InputError("Invalid input in " + (where.empty() ? source : where) + ", subsection '" + subsection +
                     "', entry '" + entry + "': " + what);
  }



  void
  require_positive(const double value, const std::string &source, const std::string &subsection,
                   const std::string &entry)
  {
    if (!(value > 0) || !std::isfinite(value))
      input_error(source, subsection, entry, "the value " + std::to_string(value) + " is not allowed; it must be > 0");
  }



  std::string
  plain_message(const std::exception &e)
  {
    if (const auto *deal = dynamic_cast<const dealii::ExceptionBase *>(&e))
      {
        std::ostringstream info;
        deal->print_info(info);
        return dealii::Utilities::trim(info.str());
      }
    return e.what();
  }
} // namespace veisph
