// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_boundary_body_force_h
#define veisph_boundary_body_force_h

#include <deal.II/base/function_parser.h>

#include <veisph/core/types.h>

#include <memory>
#include <string>

namespace veisph
{
  /**
   * The body force f(x, y, t) of 'Physics/Body force'. An expression that
   * names none of x, y, t is a constant and is evaluated once; otherwise
   * value() evaluates the expressions at the time of the last set_time().
   * A control force (set_control()) is added to either.
   */
  class BodyForce
  {
  public:
    /** @p expressions: "f_x; f_y" (checked by PhysicsParameters). */
    explicit BodyForce(const std::string &expressions);

    /** Whether f depends on neither position nor time. */
    bool
    is_constant() const
    {
      return constant;
    }

    /** f of a constant expression (its value at the origin at t = 0 otherwise), without the control force. */
    const Vector2 &
    constant_value() const
    {
      return constant_force;
    }

    /** The time at which value() evaluates. */
    void
    set_time(const double t)
    {
      function->set_time(t);
    }

    /** A uniform force added to the expression's from now on ('Flow rate control'). */
    void
    set_control(const Vector2 &f)
    {
      controlled = true;
      control    = f;
    }

    /** f at @p x (with the control force, if any). */
    Vector2
    value(const Point2 &x) const
    {
      Vector2 f = constant ? constant_force : Vector2({function->value(x, 0), function->value(x, 1)});
      if (controlled)
        f += control;
      return f;
    }

  private:
    std::unique_ptr<dealii::FunctionParser<dim>> function;
    bool                                         constant = false;
    Vector2                                      constant_force;
    bool                                         controlled = false;
    Vector2                                      control;
  };
} // namespace veisph

#endif
