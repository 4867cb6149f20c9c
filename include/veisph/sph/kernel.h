// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_sph_kernel_h
#define veisph_sph_kernel_h

#include <veisph/core/selection.h>

#include <string>

namespace veisph
{
  /**
   * A radial SPH smoothing kernel W(r) in two dimensions.
   *
   * Two kernels are provided:
   * - `quintic`: the quintic spline of Morris (1997), support 3h,
   *   normalisation 7/(478 pi h^2), as in the reference code;
   * - `wendland c2`: the Wendland C2 kernel, support 2h, normalisation
   *   7/(4 pi h^2).
   */
  class Kernel
  {
  public:
    enum class Type
    {
      quintic,
      wendland_c2
    };

    /** Create a kernel of the given type with smoothing length @p h. */
    Kernel(const Type type, const double h);

    /** Kernel value W(r) for a distance r >= 0. */
    double
    value(const double r) const;

    /** Radial derivative dW/dr at distance r >= 0 (non-positive). */
    double
    derivative(const double r) const;

    /** Both W(r) and dW/dr in one evaluation (inline: it runs once per pair). */
    inline void
    value_and_derivative(const double r, double &w, double &dw) const;

    /** Radius beyond which W vanishes. */
    double
    support_radius() const
    {
      return support;
    }

    /** The smoothing length h. */
    double
    smoothing_length() const
    {
      return h;
    }

    /** The kernel names of the case file: "quintic", "wendland c2". */
    static const Selection<Type> type_names;

  private:
    Type   type;
    double h;
    double inv_h;
    double support;
    double normalisation;
  };



  inline void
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
                const double a2 = a * a, a4 = a2 * a2;
                w += a4 * a;
                dw -= 5.0 * a4;
              }
            if (b > 0)
              {
                const double b2 = b * b, b4 = b2 * b2;
                w -= 6.0 * b4 * b;
                dw += 30.0 * b4;
              }
            if (e > 0)
              {
                const double e2 = e * e, e4 = e2 * e2;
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
              w               = s3 * (1.0 - 0.5 * q) * (2.0 * q + 1.0);
              dw              = -5.0 * q * s3;
            }
          break;
      }
    w *= normalisation;
    dw *= c;
  }
} // namespace veisph

#endif
