// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <veisph/kernel.h>

namespace veisph
{
  namespace
  {
    inline double
    pow4(const double x)
    {
      const double x2 = x * x;
      return x2 * x2;
    }

  } // namespace



  Kernel::Kernel(const Type type, const double h)
    : type(type)
    , h(h)
    , inv_h(1.0 / h)
  {
    AssertThrow(h > 0, dealii::ExcMessage("The smoothing length must be positive."));
    switch (type)
      {
        case Type::quintic:
          support       = 3.0 * h;
          normalisation = 7.0 / (478.0 * dealii::numbers::PI * h * h);
          break;
        case Type::wendland_c2:
          support       = 2.0 * h;
          normalisation = 7.0 / (4.0 * dealii::numbers::PI * h * h);
          break;
      }
  }



  double
  Kernel::value(const double r) const
  {
    double w, dw;
    value_and_derivative(r, w, dw);
    return w;
  }



  double
  Kernel::derivative(const double r) const
  {
    double w, dw;
    value_and_derivative(r, w, dw);
    return dw;
  }



  void
  Kernel::value_and_derivative(const double r, double &w, double &dw) const
  {
    const double q = r * inv_h;
    const double c = normalisation * inv_h;
    w = dw = 0;
    switch (type)
      {
        case Type::quintic:
          {
            // W = a^5 - 6 b^5 + 15 e^5 with a = 3-q, b = 2-q, e = 1-q, each
            // term present only where its base is positive
            const double a = 3.0 - q, b = 2.0 - q, e = 1.0 - q;
            if (a > 0)
              {
                const double a4 = pow4(a);
                w += a4 * a;
                dw -= 5.0 * a4;
              }
            if (b > 0)
              {
                const double b4 = pow4(b);
                w -= 6.0 * b4 * b;
                dw += 30.0 * b4;
              }
            if (e > 0)
              {
                const double e4 = pow4(e);
                w += 15.0 * e4 * e;
                dw -= 75.0 * e4;
              }
            break;
          }
        case Type::wendland_c2:
          if (q < 2.0)
            {
              // W = s^4 (2q + 1), s = 1 - q/2; dW/dq = -5 q s^3
              const double s3 = (1.0 - 0.5 * q) * (1.0 - 0.5 * q) * (1.0 - 0.5 * q);
              w  = s3 * (1.0 - 0.5 * q) * (2.0 * q + 1.0);
              dw = -5.0 * q * s3;
            }
          break;
      }
    w *= normalisation;
    dw *= c;
  }



  Kernel::Type
  Kernel::parse_type(const std::string &name)
  {
    if (name == "quintic")
      return Type::quintic;
    if (name == "wendland c2")
      return Type::wendland_c2;
    AssertThrow(false, dealii::ExcMessage("Unknown kernel <" + name + ">; allowed: " + pattern_names()));
    return Type::quintic;
  }



  std::string
  Kernel::pattern_names()
  {
    return "quintic|wendland c2";
  }
} // namespace veisph
