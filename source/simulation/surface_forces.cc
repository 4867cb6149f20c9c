// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/mpi.h>

#include <veisph/rheology/polymer_stress.h>
#include <veisph/simulation/surface_forces.h>
#include <veisph/sph/quadratic_fit.h>

#include <cmath>

namespace veisph
{
  SurfaceForces::SurfaceForces(const MPI_Comm comm, const Geometry &geometry, const Kernel &kernel, const double volume,
                               const double dx, const unsigned int velocity_offset, const unsigned int pressure_offset,
                               const double solvent_viscosity, const PolymerStress *polymer)
    : communicator(comm)
    , geometry(geometry)
    , kernel(kernel)
    , volume(volume)
    , velocity_offset(velocity_offset)
    , pressure_offset(pressure_offset)
    , solvent_viscosity(solvent_viscosity)
    , polymer(polymer)
  {
    for (const auto &circle : geometry.get_circles())
      n_samples.push_back(
        std::max(16u, static_cast<unsigned int>(std::ceil(2 * M_PI * std::abs(circle.radius) / (0.5 * dx)))));
    result.assign(geometry.get_circles().size() * 3 * (n_parts + 1), 0.0);
  }



  void
  SurfaceForces::declare_statistics(StatisticsTable &statistics) const
  {
    const char *components[] = {"drag", "lift", "torque"};
    const char *parts[]      = {"_pressure", "_solvent", "_polymer", ""};
    for (unsigned int k = 0; k < n_samples.size(); ++k)
      for (unsigned int c = 0; c < 3; ++c)
        for (const unsigned int p : {3u, 0u, 1u, 2u})
          if (p != 2 || polymer)
            statistics.add_column("circle" + std::to_string(k + 1) + "_" + components[c] + parts[p], 8,
                                  [this, k, c, p]() { return result[index(k, c, p)]; });
  }



  void
  SurfaceForces::compute(const RealParticles &real, const unsigned int n_properties)
  {
    const auto &circles = geometry.get_circles();
    if (circles.empty())
      return;
    // fitted quantities: u_x, u_y, p and, viscoelastic, tau_xx, tau_xy, tau_yy
    const unsigned int        nq = polymer ? 6 : 3;
    const QuadraticFit        fit(nq, kernel.smoothing_length());
    const double              s = kernel.support_radius();
    std::vector<unsigned int> first(circles.size() + 1, 0);
    for (unsigned int k = 0; k < circles.size(); ++k)
      first[k + 1] = first[k] + n_samples[k];
    std::vector<double> sums(std::size_t(first.back()) * fit.stride(), 0.0);
    double              q[6];
    // the periodic images of the centres: a particle may lie within the support of a circle's
    // surface and of its image's
    std::vector<Vector2> images;
    for (const int a : {-1, 0, 1})
      for (const int b : {-1, 0, 1})
        if ((a == 0 || geometry.is_periodic(0)) && (b == 0 || geometry.is_periodic(1)))
          images.push_back(Vector2({a * geometry.period(0), b * geometry.period(1)}));
    for (unsigned int i = 0; i < real.n_local; ++i)
      for (unsigned int k = 0; k < circles.size(); ++k)
        for (const Vector2 &image : images)
          {
            const double  R = std::abs(circles[k].radius);
            const Vector2 d = real.position[i] - (circles[k].centre + image);
            const double  r = d.norm();
            if (std::abs(r - R) >= s || r == 0)
              continue;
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
            // the samples within the support: |x - sample|^2 = r^2 + R^2 - 2 r R cos(dtheta) < s^2
            const unsigned int n     = n_samples[k];
            const double       delta = 2 * M_PI / n;
            const double       c     = (r * r + R * R - s * s) / (2 * r * R);
            const double       half  = c <= -1 ? M_PI : std::acos(std::min(1.0, c));
            const double       theta = std::atan2(d[1], d[0]);
            const int          lo    = static_cast<int>(std::floor((theta - half) / delta - 0.5));
            const int          hi    = static_cast<int>(std::ceil((theta + half) / delta - 0.5));
            for (int m = lo; m <= hi && m < lo + static_cast<int>(n); ++m)
              {
                const double  angle  = (m + 0.5) * delta;
                const Vector2 sample = R * Vector2({std::cos(angle), std::sin(angle)});
                const Vector2 e      = d - sample;
                if (e.norm_square() >= s * s)
                  continue;
                const unsigned int j = first[k] + ((m % static_cast<int>(n)) + n) % n;
                fit.add(&sums[std::size_t(j) * fit.stride()], e, kernel.value(e.norm()) * volume, q);
              }
          }
    dealii::Utilities::MPI::sum(sums, communicator, sums);

    std::fill(result.begin(), result.end(), 0.0);
    double  value[6];
    Vector2 gradient[6];
    for (unsigned int k = 0; k < circles.size(); ++k)
      {
        const double R = std::abs(circles[k].radius), ds = 2 * M_PI * R / n_samples[k];
        for (unsigned int m = 0; m < n_samples[k]; ++m)
          {
            if (!fit.solve(&sums[std::size_t(first[k] + m) * fit.stride()], value, gradient))
              continue;
            const double  angle = (m + 0.5) * 2 * M_PI / n_samples[k];
            const Vector2 radial({std::cos(angle), std::sin(angle)});
            // the normal from the body into the fluid
            const Vector2 normal = circles[k].radius > 0 ? radial : -radial;
            Vector2       part[n_parts];
            part[0] = -value[2] * normal;
            Matrix2 strain;
            for (unsigned int a = 0; a < dim; ++a)
              for (unsigned int b = 0; b < dim; ++b)
                strain[a][b] = gradient[a][b] + gradient[b][a];
            part[1] = solvent_viscosity * (strain * normal);
            if (polymer)
              part[2] =
                Vector2({value[3] * normal[0] + value[4] * normal[1], value[4] * normal[0] + value[5] * normal[1]});
            for (unsigned int p = 0; p < n_parts; ++p)
              {
                const double torque = R * cross(radial, part[p]);
                for (const unsigned int at : {p, n_parts})
                  {
                    result[index(k, 0, at)] += part[p][0] * ds;
                    result[index(k, 1, at)] += part[p][1] * ds;
                    result[index(k, 2, at)] += torque * ds;
                  }
              }
          }
      }
  }
} // namespace veisph
