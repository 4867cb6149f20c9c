// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/numbers.h>
#include <deal.II/base/utilities.h>

#include <deal.II/lac/vector.h>

#include <veisph/core/expression.h>
#include <veisph/core/input_error.h>

#include <cmath>
#include <map>

namespace veisph
{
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
    try
      {
        dealii::FunctionParser<2> f(n_components);
        f.initialize("x,y,t", parts, std::map<std::string, double>{{"pi", M_PI}}, true);
        dealii::Vector<double> v(n_components);
        f.vector_value(dealii::Point<2>(0.123, 0.456), v);
      }
    catch (const std::exception &e)
      {
        input_error(source, subsection, entry,
                    "the expression <" + expressions + ">" + which +
                      " does not parse as a function of x, y, t: " + std::string(e.what()).substr(0, 300));
      }
  }
} // namespace veisph
