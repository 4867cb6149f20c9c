// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/exceptions.h>

#include <veisph/boundary/geometry.h>
#include <veisph/core/input_error.h>

#include <cmath>
#include <sstream>

namespace veisph
{
  namespace
  {
    [[noreturn]] void
    geometry_error(const std::string &source, const std::string &entry, const std::string &what)
    {
      input_error(source, "Geometry", entry, what);
    }

    bool
    segments_intersect(const Point2 &p1, const Point2 &p2, const Point2 &q1, const Point2 &q2)
    {
      const double d1 = cross(p2 - p1, q1 - p1);
      const double d2 = cross(p2 - p1, q2 - p1);
      const double d3 = cross(q2 - q1, p1 - q1);
      const double d4 = cross(q2 - q1, p2 - q1);
      return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
    }

    double
    distance_to_segment(const Point2 &x, const Point2 &a, const Point2 &b)
    {
      const Vector2 e = b - a;
      const double  s = std::max(0.0, std::min(1.0, ((x - a) * e) / (e * e)));
      return (x - (a + s * e)).norm();
    }
  } // namespace



  Geometry::Geometry(const std::vector<Point2> &nodes, const std::vector<PatchType> &types,
                     const std::vector<int>                                                 &partners,
                     const std::vector<std::function<double(const Point2 &, const double)>> &velocities,
                     const std::vector<Circle> &circles_in, const std::string &source_name)
    : circles(circles_in)
    , source(source_name)
  {
    const unsigned int n = nodes.size();
    if (n < 3)
      geometry_error(source, "Nodes",
                     "the boundary polygon needs at least 3 nodes, " + std::to_string(n) +
                       " given (the polygon closes itself: do not repeat the first node)");
    if (types.size() != n)
      geometry_error(source, "Patch types",
                     "one type per patch is needed (" + std::to_string(n) + " patches for " + std::to_string(n) +
                       " nodes), " + std::to_string(types.size()) + " given");
    if (partners.size() != n)
      geometry_error(source, "Periodic partners",
                     "one entry per patch is needed (" + std::to_string(n) + "), " + std::to_string(partners.size()) +
                       " given; use 0 for non-periodic patches");
    if (velocities.size() != n)
      geometry_error(source, "Patch velocities",
                     "one expression per patch is needed (" + std::to_string(n) + "), " +
                       std::to_string(velocities.size()) + " given");

    build_polygon(nodes, types, velocities);
    check_periodic_partners(nodes, types, partners);
    check_circles();
  }



  void
  Geometry::build_polygon(const std::vector<Point2> &nodes, const std::vector<PatchType> &types,
                          const std::vector<std::function<double(const Point2 &, const double)>> &velocities)
  {
    const unsigned int n = nodes.size();
    lower_corner         = nodes[0];
    upper_corner         = nodes[0];
    double area2         = 0;
    for (unsigned int k = 0; k < n; ++k)
      {
        const Point2 &a = nodes[k];
        const Point2 &b = nodes[(k + 1) % n];
        if ((b - a).norm() < 1e-12)
          geometry_error(source, "Nodes",
                         "nodes " + std::to_string(k + 1) + " and " + std::to_string((k + 1) % n + 1) +
                           " coincide: the polygon is open or repeats a node");
        area2 += cross(a - Point2(), b - Point2());
        for (unsigned int d = 0; d < dim; ++d)
          {
            lower_corner[d] = std::min(lower_corner[d], a[d]);
            upper_corner[d] = std::max(upper_corner[d], a[d]);
          }
        Patch p;
        p.a                   = a;
        p.b                   = b;
        p.type                = types[k];
        p.tangential_velocity = velocities[k];
        patches.push_back(p);
      }
    for (unsigned int k = 0; k < n; ++k)
      for (unsigned int l = k + 2; l < n; ++l)
        if (!(k == 0 && l == n - 1) && segments_intersect(patches[k].a, patches[k].b, patches[l].a, patches[l].b))
          geometry_error(source, "Nodes",
                         "patches " + std::to_string(k + 1) + " and " + std::to_string(l + 1) +
                           " intersect: the polygon must not cross itself");
    if (area2 <= 0)
      geometry_error(source, "Nodes",
                     "the boundary polygon is clockwise or degenerate (signed area " + std::to_string(0.5 * area2) +
                       "); list the nodes counter-clockwise");
  }



  void
  Geometry::check_periodic_partners(const std::vector<Point2> &nodes, const std::vector<PatchType> &types,
                                    const std::vector<int> &partners)
  {
    // opposite, axis-aligned box sides of equal length
    const unsigned int n = nodes.size();
    for (unsigned int k = 0; k < n; ++k)
      {
        Patch &p = patches[k];
        if (p.type != PatchType::periodic)
          {
            if (partners[k] != 0)
              geometry_error(source, "Periodic partners",
                             "patch " + std::to_string(k + 1) + " is not periodic, so its partner must be 0");
            continue;
          }
        if (partners[k] < 1 || partners[k] > static_cast<int>(n) || partners[k] == static_cast<int>(k + 1))
          geometry_error(source, "Periodic partners",
                         "periodic patch " + std::to_string(k + 1) + " needs a partner patch number in 1.." +
                           std::to_string(n) + " other than itself");
        const unsigned int q = partners[k] - 1;
        if (types[q] != PatchType::periodic || partners[q] != static_cast<int>(k + 1))
          geometry_error(source, "Periodic partners",
                         "patches " + std::to_string(k + 1) + " and " + std::to_string(q + 1) +
                           " must both be periodic and name each other as partners");
        p.partner = q;
        const Patch   other(patches[q]);
        const Vector2 e  = p.b - p.a;
        const Vector2 eq = nodes[(q + 1) % n] - nodes[q];
        if ((e + eq).norm() > 1e-10 * e.norm())
          geometry_error(source, "Periodic partners",
                         "periodic patches " + std::to_string(k + 1) + " and " + std::to_string(q + 1) +
                           " must be opposite and of equal length");
        const bool vertical   = std::abs(e[0]) < 1e-12 * e.norm();
        const bool horizontal = std::abs(e[1]) < 1e-12 * e.norm();
        if (!vertical && !horizontal)
          geometry_error(source, "Patch types",
                         "periodic patch " + std::to_string(k + 1) + " must be axis-aligned (p4est periodicity)");
        const unsigned int d       = vertical ? 0 : 1; // periodic direction
        const unsigned int other_d = 1 - d;
        const bool on_side = std::abs(p.a[d] - lower_corner[d]) < 1e-12 || std::abs(p.a[d] - upper_corner[d]) < 1e-12;
        const bool spans   = std::abs(std::abs(e[other_d]) - (upper_corner[other_d] - lower_corner[other_d])) <
                           1e-10 * e.norm();
        if (!on_side || !spans)
          geometry_error(source, "Patch types",
                         "periodic patch " + std::to_string(k + 1) +
                           " must be a whole side of the bounding box of the polygon");
        periodic[d] = true;
      }
  }



  void
  Geometry::check_circles() const
  {
    // inside the domain, not cutting walls, not overlapping
    const unsigned int n = patches.size();
    for (unsigned int c = 0; c < circles.size(); ++c)
      {
        const Circle &ci = circles[c];
        if (std::abs(ci.radius) < 1e-12)
          geometry_error(source, "Circles", "circle " + std::to_string(c + 1) + " has zero radius");
        if (ci.radius > 0)
          {
            if (!inside_polygon(ci.centre))
              geometry_error(source, "Circles",
                             "obstacle circle " + std::to_string(c + 1) +
                               " has its centre outside the boundary polygon");
            for (unsigned int k = 0; k < n; ++k)
              if (patches[k].type != PatchType::periodic &&
                  distance_to_segment(ci.centre, patches[k].a, patches[k].b) <= ci.radius)
                geometry_error(source, "Circles",
                               "circle " + std::to_string(c + 1) + " cuts patch " + std::to_string(k + 1) +
                                 "; obstacles must lie inside the domain");
            for (unsigned int d = 0; d < dim; ++d)
              if (periodic[d] && 2 * ci.radius >= period(d))
                geometry_error(source, "Circles",
                               "circle " + std::to_string(c + 1) + " is wider than the periodic length");
            for (unsigned int d = 0; d < dim; ++d)
              if (periodic[d] &&
                  (ci.centre[d] - ci.radius <= lower_corner[d] || ci.centre[d] + ci.radius >= upper_corner[d]))
                geometry_error(source, "Circles",
                               "obstacle circle " + std::to_string(c + 1) + " crosses the periodic side " +
                                 std::string(d == 0 ? "x = " : "y = ") +
                                 number_to_string(ci.centre[d] - ci.radius <= lower_corner[d] ? lower_corner[d] :
                                                                                                upper_corner[d]) +
                                 ": its periodic image would be no obstacle; move it inside the periodic box");
          }
        else
          {
            if (!inside_polygon(ci.centre))
              geometry_error(source, "Circles",
                             "outer circle " + std::to_string(c + 1) +
                               " has its centre outside the boundary polygon, so it contains no fluid");
            for (unsigned int k = 0; k < n; ++k)
              if (distance_to_segment(ci.centre, patches[k].a, patches[k].b) < -ci.radius)
                geometry_error(source, "Circles",
                               "outer circle " + std::to_string(c + 1) + " cuts patch " + std::to_string(k + 1) +
                                 " of the polygon; it must lie inside the polygon (or leave 'Nodes' empty: "
                                 "the domain is then the inside of the circle)");
          }
        for (unsigned int o = 0; o < c; ++o)
          {
            const Circle &co  = circles[o];
            const double  dc  = (ci.centre - co.centre).norm();
            bool          bad = false;
            if (ci.radius > 0 && co.radius > 0)
              bad = dc <= ci.radius + co.radius;
            else if (ci.radius < 0 && co.radius < 0)
              bad = true;
            else
              {
                const double inner = std::max(ci.radius, co.radius);
                const double outer = -std::min(ci.radius, co.radius);
                bad                = dc + inner >= outer;
              }
            if (bad)
              geometry_error(source, "Circles",
                             "circles " + std::to_string(o + 1) + " and " + std::to_string(c + 1) +
                               " overlap (at most one outer circle, obstacles disjoint and inside it)");
          }
      }
  }



  bool
  Geometry::has_open_patches() const
  {
    for (const auto &p : patches)
      if (p.type == PatchType::open)
        return true;
    return false;
  }



  bool
  Geometry::inside_polygon(const Point2 &x) const
  {
    int winding = 0;
    for (const auto &p : patches)
      {
        if (p.a[1] <= x[1])
          {
            if (p.b[1] > x[1] && cross(p.b - p.a, x - p.a) > 0)
              ++winding;
          }
        else if (p.b[1] <= x[1] && cross(p.b - p.a, x - p.a) < 0)
          --winding;
      }
    return winding != 0;
  }



  bool
  Geometry::in_fluid(const Point2 &x, const double clearance) const
  {
    if (!inside_polygon(x))
      return false;
    for (const auto &c : circles)
      {
        const double r = (x - c.centre).norm();
        if (c.radius > 0 && r < c.radius + clearance)
          return false;
        if (c.radius < 0 && r > -c.radius - clearance)
          return false;
      }
    return true;
  }



  Vector2
  Geometry::wrap(Point2 &x) const
  {
    Vector2 shift;
    for (unsigned int d = 0; d < dim; ++d)
      if (periodic[d])
        {
          const double L = period(d);
          while (x[d] < lower_corner[d])
            {
              x[d] += L;
              shift[d] += L;
            }
          while (x[d] >= upper_corner[d])
            {
              x[d] -= L;
              shift[d] -= L;
            }
        }
    return shift;
  }



  void
  Geometry::check_resolution(const double support, const double spacing) const
  {
    for (unsigned int d = 0; d < dim; ++d)
      if (upper_corner[d] - lower_corner[d] < 3 * spacing)
        input_error(source, "Discretisation", "Particle spacing",
                    "the spacing " + std::to_string(spacing) +
                      " gives fewer than 3 particles across the domain; it must be at most " +
                      std::to_string((upper_corner[d] - lower_corner[d]) / 3));
    for (unsigned int d = 0; d < dim; ++d)
      if (periodic[d] && period(d) < 2 * support)
        throw InputError("Invalid input in " + source + ", subsection 'Discretisation': the kernel support (" +
                         std::to_string(support) + ") is larger than half the periodic length " +
                         std::to_string(period(d)) + "; reduce 'Particle spacing' or 'Smoothing length ratio'");
    for (unsigned int d = 0; d < dim; ++d)
      if (!periodic[d] && upper_corner[d] - lower_corner[d] < 2 * support)
        throw InputError("Invalid input in " + source + ", subsection 'Discretisation': the kernel support (" +
                         std::to_string(support) + ") is larger than half the domain extent " +
                         std::to_string(upper_corner[d] - lower_corner[d]) +
                         "; reduce 'Particle spacing' or 'Smoothing length ratio'");
  }
} // namespace veisph
