// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <veisph/boundary/body_force.h>
#include <veisph/core/expression.h>

namespace veisph
{
  BodyForce::BodyForce(const std::string &expressions)
    : function(make_function(expressions, 2))
    , constant(expressions.find_first_of("xyt") == std::string::npos)
    , constant_force({function->value(Point2(), 0), function->value(Point2(), 1)})
  {}
} // namespace veisph
