// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <veisph/simulation/parameters.h>

namespace veisph
{
  const char *default_case_prm = R"prm(# veisph embedded default case: start-up of Newtonian Poiseuille flow.
# Walls at y = 0 and 1, periodic in x, body force 8 along x, Re = 1, dx = 1/20, to t = 0.3.
subsection Time
  set End time = 0.3
end
subsection Discretisation
  set Particle spacing = 0.05
end
subsection Physics
  set Body force = 8; 0
end
subsection Geometry
  set Nodes             = 0,0 ; 1,0 ; 1,1 ; 0,1
  set Patch types       = wall, periodic, wall, periodic
  set Periodic partners = 0, 4, 0, 2
  set Patch velocities  = 0; 0; 0; 0
end
subsection Output
  set Directory          = veisph-default
  set Interval           = 0.1
  set Reference solution = poiseuille
end
)prm";
} // namespace veisph
