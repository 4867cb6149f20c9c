// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/numbers.h>
#include <deal.II/base/utilities.h>

#include <deal.II/lac/vector.h>

#include <veisph/core/expression.h>
#include <veisph/core/input_error.h>

#include <cmath>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>

namespace veisph
{
  namespace
  {
    /** Why an expression failed: muparser's message and position, or deal.II's report of it. */
    std::string
    parser_reason(const std::string &report, const std::exception &e)
    {
      std::smatch m;
      if (std::regex_search(report, m, std::regex(R"(Message:\s*<([^>]*)>)")))
        {
          std::string reason = m[1].str();
          std::smatch formula;
          if (std::regex_search(report, formula, std::regex(R"(Formula:\s*<([^>]*)>)")))
            reason += " in <" + dealii::Utilities::trim(formula[1].str()) + ">";
          return reason;
        }
      return plain_message(e);
    }
  } // namespace



  std::unique_ptr<dealii::FunctionParser<dim>>
  make_function(const std::string &expressions, const unsigned int n_components)
  {
    auto f = std::make_unique<dealii::FunctionParser<dim>>(n_components);
    f->initialize("x,y,t", dealii::Utilities::split_string_list(expressions, ';'),
                  std::map<std::string, double>{{"pi", dealii::numbers::PI}}, true);
    return f;
  }



  void
  check_expression(const std::string &expressions, const unsigned int n_components, const std::string &source,
                   const std::string &subsection, const std::string &entry, const std::string &which)
  {
    const auto parts = dealii::Utilities::split_string_list(expressions, ';');
    if (parts.size() != n_components)
      input_error(source, subsection, entry,
                  "expected " + std::to_string(n_components) + " expression(s) separated by ';', got " +
                    std::to_string(parts.size()) + " in <" + expressions + ">");
    // muparser's own report goes to std::cerr: keep it for the message instead
    std::ostringstream muparser_report;
    std::streambuf    *cerr_buffer = std::cerr.rdbuf(muparser_report.rdbuf());
    std::string        reason;
    try
      {
        dealii::FunctionParser<2> f(n_components);
        f.initialize("x,y,t", parts, std::map<std::string, double>{{"pi", M_PI}}, true);
        dealii::Vector<double> v(n_components);
        f.vector_value(dealii::Point<2>(0.123, 0.456), v);
      }
    catch (const std::exception &e)
      {
        reason = parser_reason(muparser_report.str(), e);
      }
    std::cerr.rdbuf(cerr_buffer);
    if (!reason.empty())
      input_error(source, subsection, entry,
                  "the expression <" + expressions + ">" + which +
                    " does not parse as a function of x, y, t: " + reason);
  }
} // namespace veisph
