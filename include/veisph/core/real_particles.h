// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_core_real_particles_h
#define veisph_core_real_particles_h

#include <veisph/core/types.h>

#include <vector>

namespace veisph
{
  /**
   * The real (owned and ghost) particles of this rank as flat arrays,
   * gathered from the ParticleHandler after a sort: owned particles
   * [0, n_local), ghosts [n_local, n_local + n_ghost).
   */
  struct RealParticles
  {
    unsigned int              n_local = 0;
    unsigned int              n_ghost = 0;
    std::vector<Point2>       position;
    std::vector<unsigned int> id;
    /** Global row of each particle in the pressure system. */
    std::vector<unsigned int> row;
    /** Properties, n_properties per particle, in the PropertyLayout order. */
    std::vector<double> properties;

    unsigned int
    size() const
    {
      return n_local + n_ghost;
    }
  };
} // namespace veisph

#endif
