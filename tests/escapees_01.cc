// SPDX-License-Identifier: LGPL-2.1-or-later
// Checks reflect_escapees() (no particle passes a wall): in a closed box of walls, a position just
// beyond a wall is mirrored across it; one beyond a convex corner (past the ends of both walls, which
// the per-wall rule misses) is reflected through the corner; one further beyond a wall than the kernel
// support is reflected through the nearest wall point; positions inside are unchanged. In a channel
// (walls y = 0 and 1, periodic in x) a position beyond a wall and beyond a periodic side is put back
// inside the wall at its wrapped position, and one only beyond the periodic
// side is left alone. Every result must lie inside the polygon; the count returned is checked.

#include <veisph/boundary/escapees.h>
#include <veisph/boundary/geometry.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

using namespace veisph;

namespace
{
  const double support = 0.1;

  Geometry
  box(const std::vector<PatchType> &types, const std::vector<int> &partners)
  {
    std::vector<std::function<double(const Point2 &, const double)>> v(4, [](const Point2 &, const double) {
      return 0.0;
    });
    return Geometry({Point2(0, 0), Point2(1, 0), Point2(1, 1), Point2(0, 1)}, types, partners, v, {}, "test");
  }

  unsigned int
  run(const std::string &name, const Geometry &geometry, const std::vector<Point2> &before,
      const std::vector<Point2> &expected, const unsigned int expected_count)
  {
    std::vector<Point2> x        = before;
    const unsigned int  count    = reflect_escapees(geometry, support, x.size(), x);
    unsigned int        failures = count == expected_count ? 0 : 1;
    std::cout << name << ": " << count << " positions changed (expected " << expected_count << ")\n";
    for (unsigned int i = 0; i < x.size(); ++i)
      {
        Point2 wrapped = x[i];
        geometry.wrap(wrapped);
        const bool ok = (x[i] - expected[i]).norm() < 1e-12 && geometry.inside_polygon(wrapped);
        failures += ok ? 0 : 1;
        std::cout << "  (" << before[i][0] << ", " << before[i][1] << ") -> (" << x[i][0] << ", " << x[i][1] << ")"
                  << (ok ? "" : "  WRONG") << "\n";
      }
    return failures;
  }
} // namespace



int
main()
{
  std::cout << std::setprecision(6);
  const PatchType wall = PatchType::wall, periodic = PatchType::periodic;
  unsigned int    failures = 0;
  failures += run("closed box", box({wall, wall, wall, wall}, {0, 0, 0, 0}),
                  {Point2(0.5, -0.01), Point2(-0.01, -0.02), Point2(1.02, 1.03), Point2(0.5, -0.3), Point2(0.3, 0.4),
                   Point2(0.99, 0.5)},
                  {Point2(0.5, 0.01), Point2(0.01, 0.02), Point2(0.98, 0.97), Point2(0.5, 0.3), Point2(0.3, 0.4),
                   Point2(0.99, 0.5)},
                  4);
  failures += run("channel", box({wall, periodic, wall, periodic}, {0, 4, 0, 2}),
                  {Point2(1.02, -0.01), Point2(-0.03, 0.5), Point2(0.5, 1.01)},
                  {Point2(0.02, 0.01), Point2(-0.03, 0.5), Point2(0.5, 0.99)}, 2);
  std::cout << (failures == 0 ? "all positions inside the walls" : "FAILED") << std::endl;
  return failures == 0 ? 0 : 1;
}
