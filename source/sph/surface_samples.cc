// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/mpi.h>

#include <veisph/sph/surface_samples.h>

#include <algorithm>
#include <cmath>

namespace veisph
{
  SurfaceSamples::SurfaceSamples(const Geometry &geometry, const Kernel &kernel, const double dx)
    : geometry(geometry)
    , kernel(kernel)
    , dx(dx)
    , offsets(1, 0)
  {}



  void
  SurfaceSamples::add_circle(const unsigned int k)
  {
    const double       R = std::abs(geometry.get_circles()[k].radius);
    const unsigned int n = std::max(16u, static_cast<unsigned int>(std::ceil(2 * M_PI * R / (0.5 * dx))));
    list.push_back({true, k, n, 2 * M_PI * R / n});
    offsets.push_back(offsets.back() + n);
    for (unsigned int m = 0; m < n; ++m)
      points.push_back(sample(list.size() - 1, m, 0).x);
  }



  void
  SurfaceSamples::add_patch(const unsigned int k)
  {
    const double       L = geometry.get_patches()[k].length();
    const unsigned int n = std::max(4u, static_cast<unsigned int>(std::ceil(L / (0.5 * dx))));
    list.push_back({false, k, n, L / n});
    offsets.push_back(offsets.back() + n);
    for (unsigned int m = 0; m < n; ++m)
      points.push_back(sample(list.size() - 1, m, 0).x);
  }



  SurfaceSamples::Sample
  SurfaceSamples::sample(const unsigned int k, const unsigned int m, const double t) const
  {
    const Surface &s = list[k];
    if (s.circle)
      {
        const Circle &circle = geometry.get_circles()[s.index];
        const double  R      = std::abs(circle.radius);
        const double  angle  = (m + 0.5) * 2 * M_PI / s.n;
        const Vector2 radial({std::cos(angle), std::sin(angle)});
        return {circle.centre + R * radial, circle.radius > 0 ? radial : Vector2(-radial),
                circle.omega * R * Vector2({-radial[1], radial[0]})};
      }
    const Patch  &patch = geometry.get_patches()[s.index];
    const Point2  x     = patch.a + (m + 0.5) * s.ds * patch.tangent();
    const Vector2 u_w   = patch.tangential_velocity ? patch.tangential_velocity(x, t) * patch.tangent() : Vector2();
    return {x, patch.normal(), u_w};
  }



  std::pair<int, int>
  SurfaceSamples::sample_range(const unsigned int k, const Point2 &x) const
  {
    const Surface &s       = list[k];
    const double   support = kernel.support_radius();
    if (s.circle)
      {
        // |x - sample|^2 = r^2 + R^2 - 2 r R cos(dtheta) < support^2
        const Circle &circle = geometry.get_circles()[s.index];
        const double  R      = std::abs(circle.radius);
        const Vector2 d      = x - circle.centre;
        const double  r      = d.norm();
        if (std::abs(r - R) >= support || r == 0)
          return {1, 0};
        const double delta = 2 * M_PI / s.n;
        const double c     = (r * r + R * R - support * support) / (2 * r * R);
        const double half  = c <= -1 ? M_PI : std::acos(std::min(1.0, c));
        const double theta = std::atan2(d[1], d[0]);
        const int    lo    = static_cast<int>(std::floor((theta - half) / delta - 0.5));
        const int    hi    = static_cast<int>(std::ceil((theta + half) / delta - 0.5));
        return {lo, std::min(hi, lo + static_cast<int>(s.n) - 1)};
      }
    // |d| (not d): fluid particles round a convex corner, behind the line of the patch, are fitted too
    const Patch &patch = geometry.get_patches()[s.index];
    const double d     = (x - patch.a) * patch.normal();
    if (std::abs(d) >= support)
      return {1, 0};
    const double along = (x - patch.a) * patch.tangent();
    const double half  = std::sqrt(support * support - d * d);
    return {std::max(0, static_cast<int>(std::floor((along - half) / s.ds - 0.5))),
            std::min(static_cast<int>(s.n) - 1, static_cast<int>(std::ceil((along + half) / s.ds - 0.5)))};
  }



  std::vector<double>
  SurfaceSamples::fit_sums(const MPI_Comm comm, const QuadraticFit &fit, const std::vector<Point2> &position,
                           const unsigned int n_local, const double volume,
                           const std::function<void(unsigned int, double *)> &quantities) const
  {
    const double        support = kernel.support_radius();
    std::vector<double> sums(std::size_t(offsets.back()) * fit.stride(), 0.0);
    std::vector<double> q(fit.stride());
    // the periodic images: a particle may lie within the support of a surface's samples and of its image's
    std::vector<Vector2> images;
    for (const int a : {-1, 0, 1})
      for (const int b : {-1, 0, 1})
        if ((a == 0 || geometry.is_periodic(0)) && (b == 0 || geometry.is_periodic(1)))
          images.push_back(Vector2({a * geometry.period(0), b * geometry.period(1)}));
    for (unsigned int i = 0; i < n_local; ++i)
      {
        quantities(i, q.data());
        for (unsigned int k = 0; k < list.size(); ++k)
          for (const Vector2 &image : images)
            {
              // the particle seen from the surface's image at -image
              const Point2 x     = position[i] - image;
              const auto   range = sample_range(k, x);
              const int    n     = static_cast<int>(list[k].n);
              for (int m = range.first; m <= range.second; ++m)
                {
                  const unsigned int j = offsets[k] + ((m % n) + n) % n;
                  const Vector2      e = x - points[j];
                  if (e.norm_square() >= support * support)
                    continue;
                  fit.add(&sums[std::size_t(j) * fit.stride()], e, kernel.value(e.norm()) * volume, q.data());
                }
            }
      }
    dealii::Utilities::MPI::sum(sums, comm, sums);
    return sums;
  }
} // namespace veisph
