// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/mpi.h>

#include <veisph/rheology/polymer_stress.h>
#include <veisph/simulation/surface_forces.h>
#include <veisph/sph/quadratic_fit.h>

#include <algorithm>
#include <cmath>

namespace veisph
{
  SurfaceForces::SurfaceForces(const MPI_Comm comm, const Geometry &geometry, const Kernel &kernel, const double volume,
                               const double dx, const unsigned int velocity_offset, const unsigned int pressure_offset,
                               const double solvent_viscosity, const PolymerStress *polymer, const bool wall_forces)
    : communicator(comm)
    , geometry(geometry)
    , kernel(kernel)
    , volume(volume)
    , velocity_offset(velocity_offset)
    , pressure_offset(pressure_offset)
    , solvent_viscosity(solvent_viscosity)
    , polymer(polymer)
  {
    const auto &circles = geometry.get_circles();
    for (unsigned int k = 0; k < circles.size(); ++k)
      {
        const double       R = std::abs(circles[k].radius);
        const unsigned int n = std::max(16u, static_cast<unsigned int>(std::ceil(2 * M_PI * R / (0.5 * dx))));
        surfaces.push_back({true, k, n, 2 * M_PI * R / n});
      }
    const auto &patches = geometry.get_patches();
    for (unsigned int k = 0; wall_forces && k < patches.size(); ++k)
      if (patches[k].type == PatchType::wall)
        {
          const double       L = patches[k].length();
          const unsigned int n = std::max(4u, static_cast<unsigned int>(std::ceil(L / (0.5 * dx))));
          surfaces.push_back({false, k, n, L / n});
        }
    result.assign(surfaces.size() * 3 * (n_parts + 1), 0.0);
  }



  void
  SurfaceForces::declare_statistics(StatisticsTable &statistics) const
  {
    const char *circle_components[] = {"drag", "lift", "torque"};
    const char *wall_components[]   = {"force_x", "force_y", "shear"};
    const char *parts[]             = {"_pressure", "_solvent", "_polymer", ""};
    for (unsigned int k = 0; k < surfaces.size(); ++k)
      {
        const Surface    &s    = surfaces[k];
        const std::string name = (s.circle ? "circle" : "wall") + std::to_string(s.index + 1) + "_";
        for (unsigned int c = 0; c < 3; ++c)
          for (const unsigned int p : {3u, 0u, 1u, 2u})
            if (p != 2 || polymer)
              statistics.add_column(name + (s.circle ? circle_components[c] : wall_components[c]) + parts[p], 8,
                                    [this, k, c, p]() { return result[index(k, c, p)]; });
      }
  }



  SurfaceForces::Sample
  SurfaceForces::sample(const Surface &s, const unsigned int m, const double t) const
  {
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
  SurfaceForces::sample_range(const Surface &s, const Point2 &x) const
  {
    const double support = kernel.support_radius();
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
    const Patch &patch = geometry.get_patches()[s.index];
    const double d     = (x - patch.a) * patch.normal();
    if (std::abs(d) >= support)
      return {1, 0};
    const double along = (x - patch.a) * patch.tangent();
    const double half  = std::sqrt(support * support - d * d);
    return {std::max(0, static_cast<int>(std::floor((along - half) / s.ds - 0.5))),
            std::min(static_cast<int>(s.n) - 1, static_cast<int>(std::ceil((along + half) / s.ds - 0.5)))};
  }



  void
  SurfaceForces::compute(const RealParticles &real, const unsigned int n_properties, const double t)
  {
    if (surfaces.empty())
      return;
    // fitted quantities: u_x, u_y, p and, viscoelastic, tau_xx, tau_xy, tau_yy
    const unsigned int        nq = polymer ? 6 : 3;
    const QuadraticFit        fit(nq, kernel.smoothing_length());
    const double              support = kernel.support_radius();
    std::vector<unsigned int> first(surfaces.size() + 1, 0);
    for (unsigned int k = 0; k < surfaces.size(); ++k)
      first[k + 1] = first[k] + surfaces[k].n;
    std::vector<Sample> samples(first.back());
    for (unsigned int k = 0; k < surfaces.size(); ++k)
      for (unsigned int m = 0; m < surfaces[k].n; ++m)
        samples[first[k] + m] = sample(surfaces[k], m, t);
    std::vector<double> sums(std::size_t(first.back()) * fit.stride(), 0.0);
    double              q[6];
    // the periodic images: a particle may lie within the support of a surface's samples and of its image's
    std::vector<Vector2> images;
    for (const int a : {-1, 0, 1})
      for (const int b : {-1, 0, 1})
        if ((a == 0 || geometry.is_periodic(0)) && (b == 0 || geometry.is_periodic(1)))
          images.push_back(Vector2({a * geometry.period(0), b * geometry.period(1)}));
    for (unsigned int i = 0; i < real.n_local; ++i)
      {
        const double *p = &real.properties[std::size_t(i) * n_properties];
        q[0]            = p[velocity_offset];
        q[1]            = p[velocity_offset + 1];
        q[2]            = p[pressure_offset];
        if (polymer)
          {
            const auto tau = polymer->stress(p + polymer->conformation_field());
            q[3]           = tau[0][0];
            q[4]           = tau[0][1];
            q[5]           = tau[1][1];
          }
        for (unsigned int k = 0; k < surfaces.size(); ++k)
          for (const Vector2 &image : images)
            {
              // the particle seen from the surface's image at -image
              const Point2 x     = real.position[i] - image;
              const auto   range = sample_range(surfaces[k], x);
              for (int m = range.first; m <= range.second; ++m)
                {
                  const unsigned int j = first[k] +
                                         ((m % static_cast<int>(surfaces[k].n)) + surfaces[k].n) % surfaces[k].n;
                  const Vector2 e = x - samples[j].x;
                  if (e.norm_square() >= support * support)
                    continue;
                  fit.add(&sums[std::size_t(j) * fit.stride()], e, kernel.value(e.norm()) * volume, q);
                }
            }
      }
    dealii::Utilities::MPI::sum(sums, communicator, sums);
    integrate(fit, sums, first, samples);
  }



  void
  SurfaceForces::integrate(const QuadraticFit &fit, const std::vector<double> &sums,
                           const std::vector<unsigned int> &first, const std::vector<Sample> &samples)
  {
    std::fill(result.begin(), result.end(), 0.0);
    double  value[6];
    Vector2 gradient[6];
    for (unsigned int k = 0; k < surfaces.size(); ++k)
      for (unsigned int m = 0; m < surfaces[k].n; ++m)
        {
          const unsigned int j   = first[k] + m;
          const double      *sum = &sums[std::size_t(j) * fit.stride()];
          if (!fit.solve(sum, value, gradient))
            continue;
          const Sample &at = samples[j];
          // the velocity gradient of the fit that takes the wall's velocity at the sample
          fit.anchored_gradient(sum, 0, at.wall_velocity[0], gradient[0]);
          fit.anchored_gradient(sum, 1, at.wall_velocity[1], gradient[1]);
          Vector2 part[n_parts];
          part[0] = -value[2] * at.normal;
          Matrix2 strain;
          for (unsigned int a = 0; a < dim; ++a)
            for (unsigned int b = 0; b < dim; ++b)
              strain[a][b] = gradient[a][b] + gradient[b][a];
          part[1] = solvent_viscosity * (strain * at.normal);
          if (polymer)
            part[2] = Vector2(
              {value[3] * at.normal[0] + value[4] * at.normal[1], value[4] * at.normal[0] + value[5] * at.normal[1]});
          // the third component: the torque about a circle's centre, the shear along a patch
          const Surface &s     = surfaces[k];
          const Vector2  lever = s.circle ? Vector2(at.x - geometry.get_circles()[s.index].centre) :
                                            geometry.get_patches()[s.index].tangent();
          for (unsigned int p = 0; p < n_parts; ++p)
            {
              const double third = s.circle ? cross(lever, part[p]) : lever * part[p];
              for (const unsigned int to : {p, n_parts})
                {
                  result[index(k, 0, to)] += part[p][0] * s.ds;
                  result[index(k, 1, to)] += part[p][1] * s.ds;
                  result[index(k, 2, to)] += third * s.ds;
                }
            }
        }
  }
} // namespace veisph
