// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_particles_particle_snapshot_h
#define veisph_particles_particle_snapshot_h

#include <veisph/core/types.h>

#include <vector>

namespace veisph
{
  /**
   * The locally owned particles at the start of a step (cell, id,
   * position and all properties), to return to after a failed step. The
   * restore rebuilds this rank's particles from it alone, so it succeeds
   * whatever the failed step did to the particle handler: particles moved,
   * sent to other ranks, lost or deleted. 24 bytes per particle plus 8 per
   * property.
   */
  struct ParticleSnapshot
  {
    /** Active cell index of each particle's cell (a locally owned cell of the same mesh partition). */
    std::vector<unsigned int> cell;
    std::vector<unsigned int> id;
    std::vector<Point2>       position;
    /** The properties of particle k at [k n, (k + 1) n), n the layout's property count. */
    std::vector<double> properties;
  };
} // namespace veisph

#endif
