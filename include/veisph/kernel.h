// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_kernel_h
#define veisph_kernel_h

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

    /** Both W(r) and dW/dr in one evaluation. */
    void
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

    /** Parse "quintic" or "wendland c2". */
    static Type
    parse_type(const std::string &name);

    /** The pattern string of the kernel names for ParameterHandler. */
    static std::string
    pattern_names();

  private:
    Type   type;
    double h;
    double inv_h;
    double support;
    double normalisation;
  };
} // namespace veisph

#endif
