// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/utilities.h>

#include <veisph/boundary/mirrors.h>
#include <veisph/core/expression.h>
#include <veisph/core/physics_parameters.h>
#include <veisph/core/run_failure.h>
#include <veisph/sph/operators.h>
#include <veisph/thermal/temperature.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace veisph
{
  using namespace dealii;

  namespace
  {
    /**
     * The mirror code of candidate @p c: bits 4-19 of its key
     * (CandidateSet::add_derived()), 1 + k for a wall mirror of patch k,
     * 1001 + k for the corner mirror at node k (between patches k - 1 and k);
     * periodic images keep the code of the mirror they copy.
     */
    unsigned int
    mirror_code(const CandidateSet &candidates, const unsigned int c)
    {
      return static_cast<unsigned int>((candidates.key[c] >> 4) & 0xFFFFu);
    }
  } // namespace



  Temperature::Temperature(const MPI_Comm comm, const TemperatureParameters &parameters,
                           const PhysicsParameters &physics, const Geometry &geometry, const bool ale, const double dx)
    : communicator(comm)
    , geometry(geometry)
    , kappa(1.0 / std::sqrt(physics.rayleigh_number * physics.prandtl_number))
    , ale(ale)
    , dx(dx)
    , initial(make_function(parameters.initial_temperature, 1))
  {
    const unsigned int n_patches = geometry.get_patches().size();
    const unsigned int n_circles = geometry.get_circles().size();
    patch_temperature.resize(n_patches + n_circles);
    for (unsigned int k = 0; k < n_patches; ++k)
      if (geometry.get_patches()[k].type == PatchType::wall && parameters.is_fixed(k))
        patch_temperature[k] = make_function(parameters.patch_temperatures[k], 1);
    for (unsigned int k = 0; k < parameters.circle_temperatures.size(); ++k)
      if (!parameters.circle_temperatures[k].empty())
        patch_temperature[n_patches + k] = make_function(parameters.circle_temperatures[k], 1);
    flux_sum.assign(n_patches + n_circles, 0.0);
    flux_count.assign(n_patches + n_circles, 0.0);
  }



  void
  Temperature::declare_fields(PropertyLayout &scene_layout)
  {
    const auto theta0  = initial;
    temperature_offset = scene_layout.add("temperature", 1, false,
                                          [theta0](const Point2 &x, double *theta) { theta[0] = theta0->value(x); });
    layout             = &scene_layout;
  }



  void
  Temperature::declare_statistics(StatisticsTable &statistics, const RealParticles &real) const
  {
    const unsigned int n_patches = geometry.get_patches().size();
    for (unsigned int k = 0; k < patch_temperature.size(); ++k)
      if (patch_temperature[k])
        statistics.add_column(k < n_patches ? "heat_flux_" + std::to_string(k + 1) :
                                              "circle" + std::to_string(k - n_patches + 1) + "_heat_flux",
                              8, [this, k]() { return heat_flux(k); });
    const auto extreme = [this, &real](const bool maximum) {
      double value = maximum ? -std::numeric_limits<double>::max() : std::numeric_limits<double>::max();
      for (unsigned int i = 0; i < real.n_local; ++i)
        {
          const double theta = real.properties[std::size_t(i) * layout->n_properties + temperature_offset];
          value              = maximum ? std::max(value, theta) : std::min(value, theta);
        }
      return maximum ? Utilities::MPI::max(value, communicator) : Utilities::MPI::min(value, communicator);
    };
    statistics.add_column("max_temperature", 10, [extreme]() { return extreme(true); });
    statistics.add_column("min_temperature", 10, [extreme]() { return extreme(false); });
  }



  double
  Temperature::heat_flux(const unsigned int k) const
  {
    const double sum   = Utilities::MPI::sum(flux_sum[k], communicator);
    const double count = Utilities::MPI::sum(flux_count[k], communicator);
    return count > 0 ? -sum / count : 0.0;
  }



  double
  Temperature::wall_temperature(const unsigned int k, const Point2 &x, const double time) const
  {
    patch_temperature[k]->set_time(time);
    return patch_temperature[k]->value(x);
  }



  void
  Temperature::update(const double dt, const double time, const unsigned int step, CandidateSet &candidates,
                      const NeighbourList &neighbours, const std::vector<Vector2> &delta_r, RealParticles &real)
  {
    const unsigned int np      = layout->n_properties;
    const unsigned int n_local = real.n_local;
    theta_start.resize(real.size());
    for (unsigned int i = 0; i < real.size(); ++i)
      theta_start[i] = real.properties[std::size_t(i) * np + temperature_offset];
    expand(time, candidates, real);
    operators::laplacian(neighbours, theta_cand, lap_theta);
    operators::gradient(neighbours, theta_cand, grad_theta);
    unsigned int bad_id = std::numeric_limits<unsigned int>::max();
    for (unsigned int i = 0; i < n_local; ++i)
      {
        double theta = theta_start[i] + dt * kappa * lap_theta[i];
        if (ale)
          theta += grad_theta[i] * delta_r[i];
        if (!std::isfinite(theta))
          bad_id = std::min(bad_id, real.id[i]);
        real.properties[std::size_t(i) * np + temperature_offset] = theta;
      }
    bad_id = Utilities::MPI::min(bad_id, communicator);
    if (bad_id != std::numeric_limits<unsigned int>::max())
      throw RunFailure("Non-finite temperature at step " + std::to_string(step + 1) +
                       ", t = " + std::to_string(time + dt) + ", first at particle id " + std::to_string(bad_id) +
                       " (subsection Time: 'Viscous coefficient' also limits the thermal diffusion step).");
    measure_heat_flux(time, real);
  }



  void
  Temperature::expand(const double time, CandidateSet &candidates, const RealParticles &real)
  {
    const auto        &patches   = geometry.get_patches();
    const unsigned int n_patches = patches.size();
    theta_cand.resize(candidates.size());
    for (unsigned int c = 0; c < candidates.n_real; ++c)
      theta_cand[c] = theta_start[c];
    for (unsigned int c = candidates.n_real; c < candidates.size(); ++c)
      {
        const unsigned int src     = candidates.source[c];
        const double       theta   = theta_start[src];
        double             theta_m = theta;
        // the mirror's own position, without a periodic translation
        const Point2 xm = candidates.position[c] - candidates.shift[c];
        switch (candidates.base_kind[c])
          {
            case CandidateKind::wall_mirror:
              {
                const unsigned int k = mirror_code(candidates, c) - 1;
                if (patch_temperature[k])
                  theta_m = 2 * wall_temperature(k, xm + 0.5 * (real.position[src] - xm), time) - theta;
                break;
              }
            case CandidateKind::corner_mirror:
              {
                // a double reflection: two fixed (or two adiabatic) walls give
                // theta back (the two orders averaged), one fixed wall its odd reflection
                const unsigned int next = mirror_code(candidates, c) - 1001;
                const unsigned int prev = (next + n_patches - 1) % n_patches;
                const bool         fp = patch_temperature[prev] != nullptr, fn = patch_temperature[next] != nullptr;
                if (fp != fn)
                  theta_m = 2 * wall_temperature(fp ? prev : next, patches[next].a, time) - theta;
                break;
              }
            case CandidateKind::circle_mirror:
              {
                const unsigned int k = mirrors::circle_of(candidates, c);
                if (!patch_temperature[n_patches + k])
                  break; // adiabatic: the even reflection
                // theta = theta_w + theta_r (r - R) + theta_rr (r - R)^2 / 2 with theta_rr = -theta_r / R at a
                // wall of constant temperature, theta_r from the source: (theta - theta_w) / (r - R)
                const Circle &circle  = geometry.get_circles()[k];
                const double  R       = std::abs(circle.radius);
                const Vector2 rel     = real.position[src] - circle.centre;
                const double  theta_w = wall_temperature(n_patches + k, circle.centre + (R / rel.norm()) * rel, time);
                theta_m               = 2 * theta_w - theta - (rel.norm() - R) / R * (theta - theta_w);
                break;
              }
            default: // periodic images of reals
              break;
          }
        theta_cand[c] = theta_m;
        // dp/dn = theta n_y: the buoyancy's pressure difference between the mirror and its source
        if (candidates.base_kind[c] != CandidateKind::real)
          candidates.pressure_offset[c] += 0.5 * (theta + theta_m) * (xm[1] - real.position[src][1]);
      }
  }



  void
  Temperature::measure_heat_flux(const double time, const RealParticles &real)
  {
    const auto        &patches   = geometry.get_patches();
    const unsigned int n_patches = patches.size();
    std::fill(flux_sum.begin(), flux_sum.end(), 0.0);
    std::fill(flux_count.begin(), flux_count.end(), 0.0);
    // theta = theta_w + g d + c d^2 with n . grad theta = g + 2 c d at the particle
    const auto add = [&](const unsigned int k, const unsigned int i, const Point2 &foot, const double d,
                         const Vector2 &n) {
      flux_sum[k] += 2 * (theta_start[i] - wall_temperature(k, foot, time)) / d - n * grad_theta[i];
      flux_count[k] += 1;
    };
    for (unsigned int k = 0; k < n_patches; ++k)
      {
        if (!patch_temperature[k])
          continue;
        const Patch  &patch = patches[k];
        const Vector2 n     = patch.normal();
        const Vector2 t     = patch.tangent();
        const double  len   = patch.length();
        for (unsigned int i = 0; i < real.n_local; ++i)
          {
            const Point2 &x = real.position[i];
            const double  d = (x - patch.a) * n;
            const double  s = (x - patch.a) * t;
            if (d <= 0 || d > dx || s < 0 || s > len)
              continue;
            add(k, i, x - d * n, d, n);
          }
      }
    const auto &circles = geometry.get_circles();
    for (unsigned int k = 0; k < circles.size(); ++k)
      {
        if (!patch_temperature[n_patches + k])
          continue;
        const double R = std::abs(circles[k].radius);
        for (unsigned int i = 0; i < real.n_local; ++i)
          {
            const Vector2 rel = real.position[i] - circles[k].centre;
            const double  r   = rel.norm();
            // the distance from the circle and the normal into the fluid
            const double d = circles[k].radius > 0 ? r - R : R - r;
            if (d <= 0 || d > dx)
              continue;
            const Vector2 radial = rel / r;
            add(n_patches + k, i, circles[k].centre + R * radial, d, circles[k].radius > 0 ? radial : -radial);
          }
      }
  }
} // namespace veisph
