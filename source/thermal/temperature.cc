// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/utilities.h>

#include <veisph/boundary/mirrors.h>
#include <veisph/core/expression.h>
#include <veisph/core/physics_parameters.h>
#include <veisph/core/run_failure.h>
#include <veisph/sph/operators.h>
#include <veisph/sph/quadratic_fit.h>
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
                           const PhysicsParameters &physics, const Geometry &geometry, const Kernel &kernel,
                           const double volume, const bool ale, const double dx)
    : communicator(comm)
    , geometry(geometry)
    , kernel(kernel)
    , kappa(1.0 / std::sqrt(physics.rayleigh_number * physics.prandtl_number))
    , volume(volume)
    , ale(ale)
    , initial(make_function(parameters.initial_temperature, 1))
    , samples(geometry, kernel, dx)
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
    for (unsigned int k = 0; k < n_patches + n_circles; ++k)
      if (patch_temperature[k])
        {
          if (k < n_patches)
            samples.add_patch(k);
          else
            samples.add_circle(k - n_patches);
          flux_surface.push_back(k);
        }
    flux.assign(n_patches + n_circles, 0.0);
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
    return flux[k];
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
    std::fill(flux.begin(), flux.end(), 0.0);
    if (flux_surface.empty())
      return;
    const QuadraticFit        fit(1, kernel.smoothing_length());
    const std::vector<double> sums =
      samples.fit_sums(communicator, fit, real.position, real.n_local, volume,
                       [this](const unsigned int i, double *q) { q[0] = theta_start[i]; });
    for (unsigned int s = 0; s < flux_surface.size(); ++s)
      {
        const unsigned int k       = flux_surface[s];
        const auto        &surface = samples.surfaces()[s];
        for (unsigned int m = 0; m < surface.n; ++m)
          {
            // n . grad theta of the fit that takes the wall temperature at the sample
            const SurfaceSamples::Sample at = samples.sample(s, m, time);
            Vector2                      gradient;
            if (fit.anchored_gradient(&sums[std::size_t(samples.first(s) + m) * fit.stride()], 0,
                                      wall_temperature(k, at.x, time), gradient))
              flux[k] -= (at.normal * gradient) * surface.ds;
          }
        flux[k] /= surface.n * surface.ds;
      }
  }
} // namespace veisph
