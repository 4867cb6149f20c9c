// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/symmetric_tensor.h>

#include <veisph/boundary/mirrors.h>

#include <cmath>

namespace veisph
{
  namespace mirrors
  {
    void
    add_mirrors(const Geometry &geometry, const double support, const double time, const ForceFunction &force,
                CandidateSet &candidates)
    {
      const unsigned int n_real   = candidates.n_real;
      const auto        &patches  = geometry.get_patches();
      const unsigned int n_patch  = patches.size();
      const Matrix2      minus_id = -identity_matrix();
      const Matrix2      id       = identity_matrix();
      constexpr double   tiny     = 1e-12;
      // (the distances of a point on the bisector of a concave corner agree to round-off only)
      const double tie = 1e-9 * support;

      // walls
      for (unsigned int k = 0; k < n_patch; ++k)
        {
          const Patch &patch = patches[k];
          if (patch.type != PatchType::wall)
            continue;
          const Vector2 t   = patch.tangent();
          const Vector2 n   = patch.normal();
          const double  len = patch.length();
          // the wall neighbours that meet this patch at a concave corner (interior angle > 180 degrees)
          const Patch &prev          = patches[(k + n_patch - 1) % n_patch];
          const Patch &next          = patches[(k + 1) % n_patch];
          const bool   concave_start = prev.type == PatchType::wall && cross(prev.tangent(), t) < -tiny;
          const bool   concave_end   = next.type == PatchType::wall && cross(t, next.tangent()) < -tiny;
          const auto   depth_below   = [](const Patch &p, const Point2 &y) { return -((y - p.a) * p.normal()); };
          for (unsigned int c = 0; c < n_real; ++c)
            {
              const Point2 x = candidates.position[c];
              const double d = (x - patch.a) * n;
              const double s = (x - patch.a) * t;
              if (d <= tiny || d > support || s < 0 || s > len)
                continue;
              const Point2 xm = x - 2 * d * n;
              if (geometry.inside_polygon(xm))
                continue; // the reflection lies in the fluid
              // the solid wedge of a concave corner is mirrored by both walls: each keeps the part of it
              // nearer to itself (ties to the patch that ends at the corner), so that it is covered once
              if (concave_end)
                {
                  const double d_next = depth_below(next, xm);
                  if (d_next > tiny && d_next < d - tie)
                    continue;
                }
              if (concave_start)
                {
                  const double d_prev = depth_below(prev, xm);
                  if (d_prev > tiny && d_prev <= d + tie)
                    continue;
                }
              const Point2 foot = x - d * n;
              const double Uw   = patch.tangential_velocity(foot, time);
              candidates.add_derived(c, xm, CandidateKind::wall_mirror, minus_id, 2 * Uw * t, force(foot) * (xm - x), n,
                                     1 + k);
            }
        }

      // convex wall-wall corners
      for (unsigned int k = 0; k < n_patch; ++k)
        {
          const Patch &prev = patches[(k + n_patch - 1) % n_patch];
          const Patch &next = patches[k];
          if (prev.type != PatchType::wall || next.type != PatchType::wall)
            continue;
          if (cross(prev.tangent(), next.tangent()) <= tiny)
            continue; // concave or collinear
          const Point2 node = next.a;
          for (unsigned int c = 0; c < n_real; ++c)
            {
              const Point2 x = candidates.position[c];
              if ((x - node).norm() > support)
                continue;
              const Point2 xm(2 * node[0] - x[0], 2 * node[1] - x[1]);
              Vector2      n = x - xm;
              n /= n.norm();
              candidates.add_derived(c, xm, CandidateKind::corner_mirror, id, Vector2(), force(node) * (xm - x), n,
                                     1001 + k);
            }
        }

      // circles
      const auto &circles = geometry.get_circles();
      for (unsigned int k = 0; k < circles.size(); ++k)
        {
          const Circle &circle = circles[k];
          const double  R      = std::abs(circle.radius);
          for (unsigned int c = 0; c < n_real; ++c)
            {
              const Point2  x   = candidates.position[c];
              const Vector2 rel = x - circle.centre;
              const double  rho = rel.norm();
              const double  d   = circle.radius > 0 ? rho - R : R - rho;
              if (d <= tiny || d > support || rho < tiny)
                continue;
              const Vector2 radial = rel / rho;
              const Point2  xm     = circle.centre + (2 * R - rho) * radial;
              const Point2  foot   = circle.centre + R * radial;
              const Vector2 uw({-circle.omega * R * radial[1], circle.omega * R * radial[0]});
              const Vector2 n = circle.radius > 0 ? radial : -radial;
              candidates.add_derived(c, xm, CandidateKind::circle_mirror, minus_id, 2 * uw, force(foot) * (xm - x), n,
                                     circle_code + k);
            }
        }
    }



    void
    add_periodic_images(const Geometry &geometry, const Point2 &lo, const Point2 &hi, CandidateSet &candidates)
    {
      if (!geometry.is_periodic(0) && !geometry.is_periodic(1))
        return;
      const Matrix2      id = identity_matrix();
      const unsigned int n  = candidates.size();
      const int          rx = geometry.is_periodic(0) ? 1 : 0;
      const int          ry = geometry.is_periodic(1) ? 1 : 0;
      const double       Lx = geometry.period(0);
      const double       Ly = geometry.period(1);
      for (unsigned int c = 0; c < n; ++c)
        for (int sx = -rx; sx <= rx; ++sx)
          for (int sy = -ry; sy <= ry; ++sy)
            {
              if (sx == 0 && sy == 0)
                continue;
              const Point2 x = candidates.position[c] + Vector2({sx * Lx, sy * Ly});
              if (x[0] < lo[0] || x[0] > hi[0] || x[1] < lo[1] || x[1] > hi[1])
                continue;
              const unsigned int code = 1 + 3 * (sx + 1) + (sy + 1);
              candidates.add_derived(c, x, CandidateKind::periodic_image, id, Vector2(), 0.0, Vector2(), code);
            }
    }
  } // namespace mirrors
} // namespace veisph
