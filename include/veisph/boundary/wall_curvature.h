// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_boundary_wall_curvature_h
#define veisph_boundary_wall_curvature_h

#include <veisph/boundary/body_force.h>
#include <veisph/boundary/candidates.h>
#include <veisph/core/real_particles.h>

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
   */
  void
  correct_wall_mirrors(const RealParticles &real, const unsigned int n_properties,
                       const unsigned int pressure_gradient_offset, const BodyForce &force, const double viscosity,
                       CandidateSet &candidates, const bool buoyancy = false,
                       const unsigned int temperature_offset = 0);
} // namespace veisph

#endif
