// SPDX-License-Identifier: LGPL-2.1-or-later
// Checks the wall mirrors of mirrors::add_mirrors at a concave corner (interior angle 270 degrees): in the
// L-shaped domain (0,0) (2,0) (2,1) (1,1) (1,2) (0,2), the solid wedge x > 1, y > 1 behind the corner (1,1) is
// reached by the mirrors of both walls that meet there. Every lattice point of the wedge within the support of
// a wall must carry exactly one wall mirror, made by the nearer wall (a tie: the patch that ends at the
// corner), with that wall's velocity and pressure rule; no mirror may lie in the fluid. The same is checked
// along the straight parts of the two walls, and a convex corner of the same domain keeps its corner mirror.

#include <veisph/boundary/candidates.h>
#include <veisph/boundary/geometry.h>
#include <veisph/boundary/geometry_parameters.h>
#include <veisph/boundary/mirrors.h>

#include <cmath>
#include <iostream>
#include <map>
#include <utility>
#include <vector>

using namespace veisph;

int
main()
{
  const double  dx      = 0.05;
  const double  support = 3 * 1.3 * dx;
  const Vector2 force({1.0, -2.0});
  const auto    f = [&](const Point2 &) { return force; };

  GeometryParameters g;
  g.nodes             = {Point2(0, 0), Point2(2, 0), Point2(2, 1), Point2(1, 1), Point2(1, 2), Point2(0, 2)};
  g.patch_types       = std::vector<PatchType>(6, PatchType::wall);
  g.periodic_partners = std::vector<int>(6, 0);
  // the two walls at the concave corner move: patch 3 from (2,1) to (1,1) at 0.5, patch 4 up at -0.25
  g.patch_velocities  = {"0", "0", "0.5", "-0.25", "0", "0"};
  const auto geometry = g.make_geometry("mirrors_03");

  std::vector<Point2>       x;
  std::vector<unsigned int> ids;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i)
      {
        const Point2 p((i + 0.5) * dx, (j + 0.5) * dx);
        if (geometry->in_fluid(p, 0.25 * dx))
          {
            x.push_back(p);
            ids.push_back(ids.size());
          }
      }
  CandidateSet candidates;
  candidates.reset(x, ids, x.size());
  mirrors::add_mirrors(*geometry, support, 0, f, candidates);

  // the wall mirrors by lattice position
  const auto key = [&](const Point2 &p) {
    return std::make_pair(static_cast<int>(std::floor(p[0] / dx)), static_cast<int>(std::floor(p[1] / dx)));
  };
  std::map<std::pair<int, int>, std::vector<unsigned int>> at;
  unsigned int                                             failures = 0, corner_mirrors = 0;
  for (unsigned int c = candidates.n_real; c < candidates.size(); ++c)
    {
      if (candidates.kind[c] == CandidateKind::corner_mirror)
        ++corner_mirrors;
      if (candidates.kind[c] != CandidateKind::wall_mirror)
        continue;
      at[key(candidates.position[c])].push_back(c);
      if (geometry->inside_polygon(candidates.position[c]))
        {
          std::cout << "wall mirror " << c << " lies in the fluid" << std::endl;
          ++failures;
        }
    }

  // patch 3 (index 2) runs from (2,1) to (1,1) and ends at the corner; patch 4 (index 3) starts there
  const auto  &patches = geometry->get_patches();
  unsigned int checked = 0, by_count[3] = {0, 0, 0};
  for (int j = 20; j < 40; ++j)
    for (int i = 20; i < 40; ++i)
      {
        const Point2 y((i + 0.5) * dx, (j + 0.5) * dx);
        const double d3 = y[1] - 1, d4 = y[0] - 1; // depths behind patch 3 (y = 1) and patch 4 (x = 1)
        if (std::min(d3, d4) > support - 1e-9)
          continue; // beyond the reach of both walls
        ++checked;
        const auto        &list = at[key(y)];
        const unsigned int n    = list.size();
        ++by_count[std::min(n, 2u)];
        if (n != 1)
          {
            std::cout << "solid point (" << y[0] << ", " << y[1] << "): " << n << " wall mirrors" << std::endl;
            ++failures;
            continue;
          }
        // made by the nearer wall, with its rules
        const unsigned int c     = list[0];
        const unsigned int k     = d3 <= d4 ? 2 : 3;
        const Patch       &wall  = patches[k];
        const Point2      &src   = candidates.position[candidates.source[c]];
        const double       d     = (src - wall.a) * wall.normal();
        const Point2       foot  = src - d * wall.normal();
        const Vector2      u_off = 2 * wall.tangential_velocity(foot, 0) * wall.tangent();
        const bool         ok    = (candidates.position[c] - (src - 2 * d * wall.normal())).norm() < 1e-12 &&
                        (candidates.velocity_offset[c] - u_off).norm() < 1e-12 &&
                        std::abs(candidates.velocity_map[c][0][0] + 1) < 1e-15 &&
                        std::abs(candidates.pressure_offset[c] - force * (candidates.position[c] - src)) < 1e-12 &&
                        (candidates.normal[c] - wall.normal()).norm() < 1e-12;
        if (!ok)
          {
            std::cout << "solid point (" << y[0] << ", " << y[1] << "): the mirror is not that of patch " << k + 1
                      << std::endl;
            ++failures;
          }
      }
  std::cout << "concave corner (1, 1): " << checked << " solid lattice points within the walls' reach: " << by_count[1]
            << " with one wall mirror, " << by_count[2] << " with two or more, " << by_count[0] << " with none"
            << std::endl;
  std::cout << "convex corners: " << corner_mirrors << " corner mirrors" << std::endl;
  std::cout << (failures == 0 ? "OK" : "FAILED") << std::endl;
  return failures == 0 ? 0 : 1;
}
