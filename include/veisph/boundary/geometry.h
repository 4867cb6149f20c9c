// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_boundary_geometry_h
#define veisph_boundary_geometry_h

#include <veisph/core/types.h>

#include <functional>
#include <string>
#include <vector>

namespace veisph
{
  /** What a boundary patch is (VEISPH description, section IV). */
  enum class PatchType
  {
    open,
    wall,
    periodic
  };

  /**
   * A straight boundary patch from node a to node b of the counter-clockwise
   * boundary polygon. The fluid lies to the left of a->b, so the inward unit
   * normal is (-t_y, t_x) for the unit tangent t = (b-a)/|b-a|.
   */
  struct Patch
  {
    Point2    a;
    Point2    b;
    PatchType type = PatchType::wall;
    /** Index (0-based) of the partner patch; only for periodic patches. */
    unsigned int partner = 0;
    /**
     * Tangential wall speed along t as a function of position and time
     * (positive = from a towards b).
     */
    std::function<double(const Point2 &, const double)> tangential_velocity;

    double
    length() const
    {
      return (b - a).norm();
    }
    Vector2
    tangent() const
    {
      return (b - a) / length();
    }
    Vector2
    normal() const
    {
      const Vector2 t = tangent();
      return Vector2({-t[1], t[0]});
    }
  };

  /**
   * A circular boundary: radius > 0 is an obstacle with fluid outside, radius <
   * 0 an outer boundary with fluid inside. Omega > 0 rotates counter-clockwise
   * (the reference code uses the opposite sign).
   */
  struct Circle
  {
    Point2 centre;
    double radius = 1;
    double omega  = 0;
  };

  /**
   * The analytic description of the computational domain: a closed
   * counter-clockwise polygon of patches plus circles. It validates itself on
   * construction and answers geometric queries; mirror particles are built from
   * it in mirrors.h.
   */
  class Geometry
  {
  public:
    /**
     * Build and validate. @p source names the input (file name) for error
     * messages. Throws ExcMessage naming the parameter on invalid input.
     */
    Geometry(const std::vector<Point2> &nodes, const std::vector<PatchType> &types,
             const std::vector<int>                                                 &partners_one_based,
             const std::vector<std::function<double(const Point2 &, const double)>> &velocities,
             const std::vector<Circle> &circles, const std::string &source);

    const std::vector<Patch> &
    get_patches() const
    {
      return patches;
    }
    const std::vector<Circle> &
    get_circles() const
    {
      return circles;
    }

    /** Lower-left and upper-right corners of the polygon's bounding box. */
    Point2
    lower() const
    {
      return lower_corner;
    }
    Point2
    upper() const
    {
      return upper_corner;
    }

    /** Whether the domain is periodic in direction @p d (0 = x, 1 = y). */
    bool
    is_periodic(const unsigned int d) const
    {
      return periodic[d];
    }

    /** Period length in direction @p d (the bounding-box extent). */
    double
    period(const unsigned int d) const
    {
      return upper_corner[d] - lower_corner[d];
    }

    /** Whether any patch is open (then the pressure has a Dirichlet part). */
    bool
    has_open_patches() const;

    /** Whether point x lies strictly inside the polygon (winding number). */
    bool
    inside_polygon(const Point2 &x) const;

    /**
     * Whether x is in the fluid region: inside the polygon, outside the
     * obstacles and inside outer circles, keeping a clearance @p clearance from
     * every circle.
     */
    bool
    in_fluid(const Point2 &x, const double clearance = 0) const;

    /** Map x into the periodic box (wrap periodic coordinates). Returns the shift applied. */
    Vector2
    wrap(Point2 &x) const;

    /**
     * Check that the kernel support fits the domain: every periodic length
     * is at least one support, circles do not cut walls and do not overlap.
     */
    void
    check_resolution(const double support, const double spacing) const;

  private:
    /** The patches of the polygon, its bounding box; checks orientation and self-intersection. */
    void
    build_polygon(const std::vector<Point2> &nodes, const std::vector<PatchType> &types,
                  const std::vector<std::function<double(const Point2 &, const double)>> &velocities);

    /** Periodic partners: mutual, opposite, of equal length, axis-aligned, whole bounding-box sides. */
    void
    check_periodic_partners(const std::vector<Point2> &nodes, const std::vector<PatchType> &types,
                            const std::vector<int> &partners);

    /** Circles: not degenerate, obstacles inside and not cutting walls, no overlaps. */
    void
    check_circles() const;

    std::vector<Patch>  patches;
    std::vector<Circle> circles;
    Point2              lower_corner;
    Point2              upper_corner;
    bool                periodic[2] = {false, false};
    std::string         source;
  };
} // namespace veisph

#endif
