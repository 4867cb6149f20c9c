// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_boundary_mirrors_h
#define veisph_boundary_mirrors_h

#include <veisph/boundary/candidates.h>
#include <veisph/boundary/geometry.h>

#include <functional>

namespace veisph
{
  /**
   * Mirror particles and periodic images (VEISPH description section IV; the
   * reference code's rules, with its inconsistent moving-corner rule
   * replaced as described below).
   *
   * Rules, for a real particle at distance 0 < d <= support from a boundary:
   * - wall patch (foot point between the patch ends): mirror at x - 2 d n,
   *   u_m = 2 U_w t - u, p_m = p + f.(x_m - x) (so dp/dn = f.n);
   *   a mirror that falls inside the fluid polygon is dropped;
   * - concave wall-wall corner (interior angle > 180 degrees, e.g. the edge of
   *   a step): the solid wedge behind it is reached by the mirrors of both
   *   walls; each wall keeps the mirrors nearer to itself than to the other
   *   wall's line (a tie goes to the patch that ends at the corner), so that
   *   every point of the wedge is covered once;
   * - convex wall-wall corner (node within support): mirror at 2 b - x,
   *   u_m = +u (a double reflection; moving walls meet at a singular corner, so
   *   the two possible offsets are averaged to zero), p_m = p + f.(x_m - x);
   * - circle: radial reflection, u_m = 2 omega x (x_w - c) - u with omega > 0
   *   counter-clockwise, p_m = p + f.(x_m - x);
   * - periodic direction: every candidate (real or mirror) is copied by +-L
   *   when the copy lies within @p region; values are copied unchanged. This
   *   covers periodic-periodic and wall-periodic corners by composition.
   */
  namespace mirrors
  {
    /** The mirror code of circle k's mirrors is circle_code + k (bits 4-19 of a candidate's key). */
    constexpr unsigned int circle_code = 2001;

    /** The index of the circle that made the circle mirror @p c (or the mirror a periodic image @p c copies). */
    inline unsigned int
    circle_of(const CandidateSet &candidates, const unsigned int c)
    {
      return ((candidates.key[c] >> 4) & 0xffffu) - circle_code;
    }

    /** Body force as a function of position (at the current time). */
    using ForceFunction = std::function<Vector2(const Point2 &)>;

    /**
     * Append wall, corner and circle mirrors of the real candidates
     * [0, candidates.n_real) to @p candidates.
     */
    void
    add_mirrors(const Geometry &geometry, const double support, const double time, const ForceFunction &force,
                CandidateSet &candidates);

    /**
     * Append periodic images of all current candidates whose translated
     * position falls inside the box [region_lower, region_upper].
     */
    void
    add_periodic_images(const Geometry &geometry, const Point2 &region_lower, const Point2 &region_upper,
                        CandidateSet &candidates);
  } // namespace mirrors
} // namespace veisph

#endif
