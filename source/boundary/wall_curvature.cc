// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <veisph/boundary/wall_curvature.h>

namespace veisph
{
  void
  correct_wall_mirrors(const RealParticles &real, const unsigned int n_properties,
                       const unsigned int pressure_gradient_offset, const BodyForce &force, const double viscosity,
                       CandidateSet &candidates, const bool buoyancy, const unsigned int temperature_offset)
  {
    for (unsigned int c = candidates.n_real; c < candidates.size(); ++c)
      if (candidates.kind[c] == CandidateKind::wall_mirror)
        {
          const unsigned int src = candidates.source[c];
          const Point2      &x   = real.position[src];
          const Vector2      n   = candidates.normal[c];
          const Vector2      tang({n[1], -n[0]});
          const double       d  = 0.5 * (x - candidates.position[c]).norm();
          const double      *gp = &real.properties[std::size_t(src) * n_properties + pressure_gradient_offset];
          Vector2            f  = force.value(x);
          if (buoyancy)
            f[1] += real.properties[std::size_t(src) * n_properties + temperature_offset];
          const Vector2 g({gp[0] - f[0], gp[1] - f[1]});
          const double  curv = (g * tang) / viscosity;
          candidates.velocity_offset[c] += (curv * d * d) * tang;
        }
  }
} // namespace veisph
