// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <veisph/sph/kernel.h>

namespace veisph
{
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



  const Selection<Kernel::Type> Kernel::type_names{{"quintic", Type::quintic}, {"wendland c2", Type::wendland_c2}};
} // namespace veisph
