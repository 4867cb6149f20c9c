// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_particles_particle_snapshot_h
#define veisph_particles_particle_snapshot_h

#include <veisph/core/types.h>

#include <cstdint>
#include <vector>

namespace veisph
{
  /**
   * Where the locally owned particles were at the start of a step (cell,
   * id, position), to return to after a failed step. It holds no
   * properties: a step must leave the particle handler's properties as
   * they were until its last check that may fail (Simulation::Implementation::advance()
   * scatters the new ones in its last phase, after them), and particles lost meanwhile keep
   * theirs in the ParticleSystem. 24 bytes per particle.
   */
  struct ParticleSnapshot
  {
    std::vector<unsigned int> cell;
    std::vector<unsigned int> id;
    std::vector<Point2>       position;
    /** Hash of the owned particles' properties (formed in debug builds only), to check the contract above. */
    std::uint64_t properties_hash = 0;
  };
} // namespace veisph

#endif
