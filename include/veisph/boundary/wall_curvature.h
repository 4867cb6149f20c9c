// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_boundary_wall_curvature_h
#define veisph_boundary_wall_curvature_h

#include <veisph/boundary/body_force.h>
#include <veisph/boundary/candidates.h>
#include <veisph/boundary/geometry.h>
#include <veisph/core/real_particles.h>

#include <vector>

namespace veisph
{
  /**
   * The wall-curvature correction of wall mirrors
   * ('Discretisation/Wall curvature correction'). At a no-slip wall moving
   * at constant speed the momentum equation reduces to
   * nu d^2 u_t / dn^2 = dp/dt - f_t. The odd reflection u_m = 2 U_w - u
   * implies a zero curvature there; adding (dp/dt - f_t) d^2 / nu to the
   * mirror's tangential velocity makes the mirror carry the quadratic
   * extension of the profile instead (d: distance of the parent from the
   * wall). grad p is the parent's from the previous step, stored at
   * @p pressure_gradient_offset of the particles' properties. For a
   * viscoelastic fluid @p viscosity is the total 1/Re: in steady shear the
   * polymer shear stress adds (1 - beta)/Re to the solvent's beta/Re (exact
   * for Oldroyd-B); feeding back the lagged polymer force instead was
   * unstable. @p force must be set to the mirrors' time. With
   * @p buoyancy (a scene with temperature) f includes the parent's
   * theta e_y, theta at @p temperature_offset of the properties.
   *
   * Circle mirrors (radial reflection of a parent at radius r = R + s d,
   * s = +1 outside an obstacle, -1 inside an outer circle) get the same
   * quadratic extension of u_theta(r) about r = R. There the momentum
   * balance at the wall is nu (u_rr + u_r/R - u_w/R^2) = (grad p - f) . e_theta,
   * with u_w = omega R: besides the pressure and force term, the curvature
   * of the wall adds u_w/R^2 - u_r/R to u_rr. The wall shear rate u_r is
   * estimated from the parent, (u_theta - u_w)/(s d), which makes that part
   * of the correction linear in the parent's velocity: it goes into the
   * mirror's velocity map (-I - s (d/R) e_theta e_theta^T) rather than into
   * its offset, so that every velocity field expanded to the mirrors (u^n,
   * u*) sees it. For the steady Taylor-Couette profile A r + B/r the
   * extension is exact to O(d^3).
   */
  void
  correct_wall_mirrors(const RealParticles &real, const unsigned int n_properties,
                       const unsigned int pressure_gradient_offset, const BodyForce &force, const double viscosity,
                       const std::vector<Circle> &circles, CandidateSet &candidates, const bool buoyancy = false,
                       const unsigned int temperature_offset = 0);
} // namespace veisph

#endif
