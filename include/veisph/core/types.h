// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_core_types_h
#define veisph_core_types_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <sstream>
#include <string>

/**
 * veisph is two-dimensional by construction (line patches and circles); this
 * header fixes the dimension and the small geometric types used everywhere.
 */
namespace veisph
{
  /** The space dimension. */
  constexpr unsigned int dim = 2;

  using Point2  = dealii::Point<dim>;
  using Vector2 = dealii::Tensor<1, dim>;
  using Matrix2 = dealii::Tensor<2, dim>;

  /** The 2x2 identity. */
  inline Matrix2
  identity_matrix()
  {
    Matrix2 m;
    m[0][0] = m[1][1] = 1.0;
    return m;
  }

  /** @p x with 10 significant digits, for error messages. */
  inline std::string
  number_to_string(const double x)
  {
    std::ostringstream s;
    s.precision(10);
    s << x;
    return s.str();
  }

  /** 2D cross product a_x b_y - a_y b_x. */
  inline double
  cross(const Vector2 &a, const Vector2 &b)
  {
    return a[0] * b[1] - a[1] * b[0];
  }
} // namespace veisph

#endif
