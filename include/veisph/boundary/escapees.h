// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_boundary_escapees_h
#define veisph_boundary_escapees_h

#include <veisph/boundary/geometry.h>
#include <veisph/core/types.h>

#include <vector>

namespace veisph
{
  /**
   * Reflect the predicted positions @p x[0, n) that crossed a wall patch (by
   * less than @p support, between the patch ends) or a circle back into the
   * fluid: x - 2 d n for a wall at signed distance d < 0, the radial
   * reflection for a circle. A position still outside the polygon after
   * that (beyond a corner between two walls, or beyond a wall by more than
   * @p support) is reflected through the nearest point of the walls, or, if
   * that is outside too, put just inside that wall: no particle passes a
   * wall. Returns how many positions were changed.
   */
  unsigned int
  reflect_escapees(const Geometry &geometry, const double support, const unsigned int n, std::vector<Point2> &x);
} // namespace veisph

#endif
