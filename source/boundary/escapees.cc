// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <veisph/boundary/escapees.h>

#include <cmath>

namespace veisph
{
  void
  reflect_escapees(const Geometry &geometry, const double support, const unsigned int n, std::vector<Point2> &x)
  {
    for (unsigned int i = 0; i < n; ++i)
      {
        for (const auto &patch : geometry.get_patches())
          {
            if (patch.type != PatchType::wall)
              continue;
            const Vector2 normal = patch.normal();
            const double  d      = (x[i] - patch.a) * normal;
            const double  s      = (x[i] - patch.a) * patch.tangent();
            if (d < 0 && d > -support && s >= 0 && s <= patch.length())
              x[i] -= 2 * d * normal;
          }
        for (const auto &c : geometry.get_circles())
          {
            const Vector2 rel = x[i] - c.centre;
            const double  rho = rel.norm();
            const double  R   = std::abs(c.radius);
            if ((c.radius > 0 && rho < R && rho > 0) || (c.radius < 0 && rho > R))
              x[i] = c.centre + (2 * R - rho) / rho * rel;
          }
      }
  }
} // namespace veisph
