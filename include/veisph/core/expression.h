// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_core_expression_h
#define veisph_core_expression_h

#include <deal.II/base/function_parser.h>

#include <veisph/core/types.h>

#include <memory>
#include <string>

namespace veisph
{
  /**
   * A dealii::FunctionParser of x, y and t for @p n_components expressions
   * separated by ';' (muparser syntax, with the constant pi).
   */
  std::unique_ptr<dealii::FunctionParser<dim>>
  make_function(const std::string &expressions, const unsigned int n_components);

  /**
   * Check that @p expressions are @p n_components expressions of x, y, t
   * that parse and evaluate; input_error() naming the entry (and @p which,
   * e.g. " of patch 2") otherwise.
   */
  void
  check_expression(const std::string &expressions, const unsigned int n_components, const std::string &source,
                   const std::string &subsection, const std::string &entry, const std::string &which = "");
} // namespace veisph

#endif
