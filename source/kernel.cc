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

    inline double
    pow5(const double x)
    {
      return pow4(x) * x;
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
    const double q = r * inv_h;
    switch (type)
      {
        case Type::quintic:
          if (q < 1.0)
            return normalisation * (pow5(3.0 - q) - 6.0 * pow5(2.0 - q) + 15.0 * pow5(1.0 - q));
          else if (q < 2.0)
            return normalisation * (pow5(3.0 - q) - 6.0 * pow5(2.0 - q));
          else if (q < 3.0)
            return normalisation * pow5(3.0 - q);
          return 0.0;
        case Type::wendland_c2:
          if (q < 2.0)
            {
              const double s = 1.0 - 0.5 * q;
              return normalisation * pow4(s) * (2.0 * q + 1.0);
            }
          return 0.0;
      }
    return 0.0;
  }



  double
  Kernel::derivative(const double r) const
  {
    const double q = r * inv_h;
    const double c = normalisation * inv_h;
    switch (type)
      {
        case Type::quintic:
          if (q < 1.0)
            return c * (-5.0 * pow4(3.0 - q) + 30.0 * pow4(2.0 - q) - 75.0 * pow4(1.0 - q));
          else if (q < 2.0)
            return c * (-5.0 * pow4(3.0 - q) + 30.0 * pow4(2.0 - q));
          else if (q < 3.0)
            return c * (-5.0 * pow4(3.0 - q));
          return 0.0;
        case Type::wendland_c2:
          if (q < 2.0)
            {
              const double s = 1.0 - 0.5 * q;
              // d/dq [s^4 (2q+1)] = -2 s^3 (2q+1) + 2 s^4 = -5 q s^3
              return c * (-5.0 * q * s * s * s);
            }
          return 0.0;
      }
    return 0.0;
  }



  void
  Kernel::value_and_derivative(const double r, double &w, double &dw) const
  {
    const double q = r * inv_h;
    const double c = normalisation * inv_h;
    switch (type)
      {
        case Type::quintic:
          {
            const double a = 3.0 - q, b = 2.0 - q, e = 1.0 - q;
            const double a4 = pow4(a), b4 = pow4(b), e4 = pow4(e);
            if (q < 1.0)
              {
                w  = normalisation * (a4 * a - 6.0 * b4 * b + 15.0 * e4 * e);
                dw = c * (-5.0 * a4 + 30.0 * b4 - 75.0 * e4);
              }
            else if (q < 2.0)
              {
                w  = normalisation * (a4 * a - 6.0 * b4 * b);
                dw = c * (-5.0 * a4 + 30.0 * b4);
              }
            else if (q < 3.0)
              {
                w  = normalisation * a4 * a;
                dw = c * (-5.0 * a4);
              }
            else
              w = dw = 0;
            return;
          }
        case Type::wendland_c2:
          w  = value(r);
          dw = derivative(r);
          return;
      }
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
