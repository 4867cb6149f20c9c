// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <veisph/boundary/mirrors.h>
#include <veisph/boundary/wall_curvature.h>

#include <cmath>

namespace veisph
{
  void
  correct_wall_mirrors(const RealParticles &real, const unsigned int n_properties,
                       const unsigned int pressure_gradient_offset, const BodyForce &force, const double viscosity,
                       const std::vector<Circle> &circles, CandidateSet &candidates, const bool buoyancy,
                       const unsigned int temperature_offset)
  {
    // (grad p - f) at the parent of candidate c
    const auto pressure_minus_force = [&](const unsigned int src) {
      const Point2 &x  = real.position[src];
      const double *gp = &real.properties[std::size_t(src) * n_properties + pressure_gradient_offset];
      Vector2       f  = force.value(x);
      if (buoyancy)
        f[1] += real.properties[std::size_t(src) * n_properties + temperature_offset];
      return Vector2({gp[0] - f[0], gp[1] - f[1]});
    };
    for (unsigned int c = candidates.n_real; c < candidates.size(); ++c)
      if (candidates.kind[c] == CandidateKind::wall_mirror)
        {
          const unsigned int src = candidates.source[c];
          const Vector2      n   = candidates.normal[c];
          const Vector2      tang({n[1], -n[0]});
          const double       d    = 0.5 * (real.position[src] - candidates.position[c]).norm();
          const double       curv = (pressure_minus_force(src) * tang) / viscosity;
          candidates.velocity_offset[c] += (curv * d * d) * tang;
        }
      else if (candidates.kind[c] == CandidateKind::circle_mirror)
        {
          const unsigned int src    = candidates.source[c];
          const Circle      &circle = circles[mirrors::circle_of(candidates, c)];
          const double       R      = std::abs(circle.radius);
          const Vector2      rel    = real.position[src] - circle.centre;
          const double       r      = rel.norm();
          const Vector2      e_t({-rel[1] / r, rel[0] / r});
          // s d = r - R: the parent's signed distance from the circle
          const double s_d = r - R;
          const double u_w = circle.omega * R;
          // u_rr d^2 = [(grad p - f) . e_t / nu + u_w / R^2] d^2 - (u_t - u_w) s d / R
          const double  fixed = ((pressure_minus_force(src) * e_t) / viscosity + u_w / (R * R)) * s_d * s_d;
          const double  k     = s_d / R;
          const Matrix2 extra = -k * outer_product(e_t, e_t);
          candidates.velocity_map[c] += extra;
          candidates.velocity_offset[c] += (fixed + k * u_w) * e_t;
        }
  }
} // namespace veisph
