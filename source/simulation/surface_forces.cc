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
    , samples(geometry, kernel, dx)
  {
    for (unsigned int k = 0; k < geometry.get_circles().size(); ++k)
      samples.add_circle(k);
    const auto &patches = geometry.get_patches();
    for (unsigned int k = 0; wall_forces && k < patches.size(); ++k)
      if (patches[k].type == PatchType::wall)
        samples.add_patch(k);
    result.assign(samples.surfaces().size() * 3 * (n_parts + 1), 0.0);
  }



  void
  SurfaceForces::declare_statistics(StatisticsTable &statistics) const
  {
    const char *circle_components[] = {"drag", "lift", "torque"};
    const char *wall_components[]   = {"force_x", "force_y", "shear"};
    const char *parts[]             = {"_pressure", "_solvent", "_polymer", ""};
    for (unsigned int k = 0; k < samples.surfaces().size(); ++k)
      {
        const auto       &s    = samples.surfaces()[k];
        const std::string name = (s.circle ? "circle" : "wall") + std::to_string(s.index + 1) + "_";
        for (unsigned int c = 0; c < 3; ++c)
          for (const unsigned int p : {3u, 0u, 1u, 2u})
            if (p != 2 || polymer)
              statistics.add_column(name + (s.circle ? circle_components[c] : wall_components[c]) + parts[p], 8,
                                    [this, k, c, p]() { return result[index(k, c, p)]; });
      }
  }



  void
  SurfaceForces::compute(const RealParticles &real, const unsigned int n_properties, const double t)
  {
    if (!enabled())
      return;
    // fitted quantities: u_x, u_y, p and, viscoelastic, tau_xx, tau_xy, tau_yy
    const QuadraticFit fit(polymer ? 6 : 3, kernel.smoothing_length());
    const auto         quantities = [&](const unsigned int i, double *q) {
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
    };
    integrate(fit, samples.fit_sums(communicator, fit, real.position, real.n_local, volume, quantities), t);
  }



  void
  SurfaceForces::integrate(const QuadraticFit &fit, const std::vector<double> &sums, const double t)
  {
    std::fill(result.begin(), result.end(), 0.0);
    double  value[6];
    Vector2 gradient[6];
    for (unsigned int k = 0; k < samples.surfaces().size(); ++k)
      for (unsigned int m = 0; m < samples.surfaces()[k].n; ++m)
        {
          const double *sum = &sums[std::size_t(samples.first(k) + m) * fit.stride()];
          if (!fit.solve(sum, value, gradient))
            continue;
          const SurfaceSamples::Sample at = samples.sample(k, m, t);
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
          const auto   &s     = samples.surfaces()[k];
          const Vector2 lever = s.circle ? Vector2(at.x - geometry.get_circles()[s.index].centre) :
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
