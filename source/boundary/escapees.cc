// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <veisph/boundary/escapees.h>

#include <cmath>
#include <limits>

namespace veisph
{
  namespace
  {
    /**
     * The point of the wall patches nearest to @p x (clamped to the patch
     * ends) and the inward normal of its patch; false if there is no wall.
     */
    bool
    nearest_wall_point(const Geometry &geometry, const Point2 &x, Point2 &q, Vector2 &normal)
    {
      double best = std::numeric_limits<double>::max();
      for (const auto &patch : geometry.get_patches())
        {
          if (patch.type != PatchType::wall)
            continue;
          const double s = std::min(std::max((x - patch.a) * patch.tangent(), 0.0), patch.length());
          const Point2 p = patch.a + s * patch.tangent();
          const double d = (x - p).norm_square();
          if (d < best)
            {
              best   = d;
              q      = p;
              normal = patch.normal();
            }
        }
      return best < std::numeric_limits<double>::max();
    }
  } // namespace



  unsigned int
  reflect_escapees(const Geometry &geometry, const double support, const unsigned int n, std::vector<Point2> &x)
  {
    unsigned int n_reflected = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        bool reflected = false;
        for (const auto &patch : geometry.get_patches())
          {
            if (patch.type != PatchType::wall)
              continue;
            const Vector2 normal = patch.normal();
            const double  d      = (x[i] - patch.a) * normal;
            const double  s      = (x[i] - patch.a) * patch.tangent();
            if (d < 0 && d > -support && s >= 0 && s <= patch.length())
              {
                x[i] -= 2 * d * normal;
                reflected = true;
              }
          }
        // still outside the polygon: beyond a corner (between the ends of
        // two walls), or at a wall beyond a periodic side. Reflected
        // through the nearest wall point (a corner: the point reflection),
        // and if that is not inside either, put just inside that wall.
        Point2 y = x[i];
        geometry.wrap(y);
        if (!geometry.inside_polygon(y))
          {
            Point2  q;
            Vector2 normal;
            if (nearest_wall_point(geometry, y, q, normal))
              {
                y = q + (q - y);
                if (!geometry.inside_polygon(y))
                  y = q + 1e-3 * support * normal;
                x[i]      = y;
                reflected = true;
              }
          }
        for (const auto &c : geometry.get_circles())
          {
            const Vector2 rel = x[i] - c.centre;
            const double  rho = rel.norm();
            const double  R   = std::abs(c.radius);
            if ((c.radius > 0 && rho < R && rho > 0) || (c.radius < 0 && rho > R))
              {
                x[i]      = c.centre + (2 * R - rho) / rho * rel;
                reflected = true;
              }
          }
        n_reflected += reflected ? 1 : 0;
      }
    return n_reflected;
  }
} // namespace veisph
