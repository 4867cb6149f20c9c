// SPDX-License-Identifier: LGPL-2.1-or-later
// Checks mirrors::add_mirrors and add_periodic_images on a 10x10 lattice in a channel (moving wall), a closed box
// (moving lid) and a doubly periodic box: counts per kind, every candidate's position, velocity map and pressure
// offset against the rules of mirrors.h re-derived here, no coinciding candidates, no mirror inside the fluid.

#include <veisph/boundary/candidates.h>
#include <veisph/boundary/geometry.h>
#include <veisph/boundary/mirrors.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

using namespace veisph;

namespace
{
  const double  dx      = 0.1;
  const double  support = 3 * 1.3 * dx;
  const Vector2 force({1.0, -2.0});
  const Vector2 u_test({0.3, 0.7});

  std::function<double(const Point2 &, const double)>
  constant_speed(const double v)
  {
    return [v](const Point2 &, const double) { return v; };
  }

  /** The unit square with the given patch types (counter-clockwise from (0,0)) and tangential speeds. */
  struct Case
  {
    std::string               name;
    std::vector<PatchType>    types;
    std::vector<int>          partners;
    std::vector<double>       speeds;
    std::vector<unsigned int> picked; // lattice indices i + 10 j of hand-picked particles

    std::vector<Point2>
    nodes() const
    {
      return {Point2(0, 0), Point2(1, 0), Point2(1, 1), Point2(0, 1)};
    }

    Geometry
    geometry() const
    {
      std::vector<std::function<double(const Point2 &, const double)>> v;
      for (const double s : speeds)
        v.push_back(constant_speed(s));
      return Geometry(nodes(), types, partners, v, {}, "test");
    }
  };

  /** One candidate as the test sees it: what it is made of and the values it carries for u_test, p = 0. */
  struct Entry
  {
    unsigned int  source;
    CandidateKind kind;
    Point2        x;
    Vector2       u;
    double        dp;
  };

  bool
  close(const Entry &a, const Entry &b)
  {
    return a.source == b.source && a.kind == b.kind && (a.x - b.x).norm() < 1e-12 && (a.u - b.u).norm() < 1e-12 &&
           std::abs(a.dp - b.dp) < 1e-12;
  }

  bool
  before(const Entry &a, const Entry &b)
  {
    const auto rx = [](const double v) { return std::round(v * 1e9); };
    return std::make_tuple(a.source, static_cast<int>(a.kind), rx(a.x[0]), rx(a.x[1])) <
           std::make_tuple(b.source, static_cast<int>(b.kind), rx(b.x[0]), rx(b.x[1]));
  }

  /**
   * The rules of mirrors.h, written out for the unit square from the case description (not from
   * Geometry): wall mirror x - 2 d n if 0 < d <= support with the foot on the patch, u_m = 2 U t - u,
   * dp = f.(x_m - x); convex wall-wall corner mirror 2 b - x within support of the node b, u_m = u,
   * dp = f.(x_m - x); then periodic copies by +-1 of everything, kept if inside the region.
   */
  std::vector<Entry>
  expected_candidates(const Case &c, const std::vector<Point2> &x, const Point2 &lo, const Point2 &hi)
  {
    const auto         nodes = c.nodes();
    const unsigned int n     = nodes.size();
    std::vector<Entry> e;
    for (unsigned int s = 0; s < x.size(); ++s)
      e.push_back({s, CandidateKind::real, x[s], u_test, 0.0});
    for (unsigned int k = 0; k < n; ++k)
      if (c.types[k] == PatchType::wall)
        {
          const Point2  a = nodes[k], b = nodes[(k + 1) % n];
          const Vector2 t = (b - a) / (b - a).norm();
          const Vector2 nn({-t[1], t[0]});
          for (unsigned int s = 0; s < x.size(); ++s)
            {
              const double d = (x[s] - a) * nn, along = (x[s] - a) * t;
              if (d > 0 && d <= support && along >= 0 && along <= (b - a).norm())
                {
                  const Point2 xm = x[s] - 2 * d * nn;
                  e.push_back({s, CandidateKind::wall_mirror, xm, 2 * c.speeds[k] * t - u_test, force * (xm - x[s])});
                }
            }
        }
    for (unsigned int k = 0; k < n; ++k)
      if (c.types[k] == PatchType::wall && c.types[(k + n - 1) % n] == PatchType::wall) // all corners are convex
        for (unsigned int s = 0; s < x.size(); ++s)
          if ((x[s] - nodes[k]).norm() <= support)
            {
              const Point2 xm(2 * nodes[k][0] - x[s][0], 2 * nodes[k][1] - x[s][1]);
              e.push_back({s, CandidateKind::corner_mirror, xm, u_test, force * (xm - x[s])});
            }
    const bool         px = c.types[1] == PatchType::periodic, py = c.types[0] == PatchType::periodic;
    const unsigned int n_base = e.size();
    for (unsigned int q = 0; q < n_base; ++q)
      for (int sx = (px ? -1 : 0); sx <= (px ? 1 : 0); ++sx)
        for (int sy = (py ? -1 : 0); sy <= (py ? 1 : 0); ++sy)
          {
            if (sx == 0 && sy == 0)
              continue;
            const Point2 y = e[q].x + Vector2({1.0 * sx, 1.0 * sy});
            if (y[0] >= lo[0] && y[0] <= hi[0] && y[1] >= lo[1] && y[1] <= hi[1])
              e.push_back({e[q].source, CandidateKind::periodic_image, y, e[q].u, e[q].dp});
          }
    return e;
  }

  const char *
  kind_name(const CandidateKind k)
  {
    switch (k)
      {
        case CandidateKind::real:
          return "real";
        case CandidateKind::wall_mirror:
          return "wall mirror";
        case CandidateKind::corner_mirror:
          return "corner mirror";
        case CandidateKind::circle_mirror:
          return "circle mirror";
        case CandidateKind::periodic_image:
          return "periodic image";
      }
    return "?";
  }

  std::string
  fmt(const Vector2 &v)
  {
    std::ostringstream s;
    s << std::fixed << std::setprecision(6) << "(" << v[0] << ", " << v[1] << ")";
    return s.str();
  }

  std::string
  fmt(const Point2 &p)
  {
    return fmt(static_cast<const Vector2 &>(p));
  }

  void
  run(const Case &c)
  {
    std::cout << "* " << c.name << std::endl;
    const Geometry            g = c.geometry();
    std::vector<Point2>       x;
    std::vector<unsigned int> ids;
    for (unsigned int j = 0; j < 10; ++j)
      for (unsigned int i = 0; i < 10; ++i)
        {
          x.emplace_back((i + 0.5) * dx, (j + 0.5) * dx);
          ids.push_back(i + 10 * j);
        }
    CandidateSet candidates;
    candidates.reset(x, ids, x.size());
    mirrors::add_mirrors(
      g, support, 0.0, [](const Point2 &) { return force; }, candidates);
    const Point2 lo(g.lower()[0] - support, g.lower()[1] - support);
    const Point2 hi(g.upper()[0] + support, g.upper()[1] + support);
    mirrors::add_periodic_images(g, lo, hi, candidates);

    // all candidates as entries
    std::vector<Entry> actual;
    for (unsigned int q = 0; q < candidates.size(); ++q)
      actual.push_back({candidates.source[q], candidates.kind[q], candidates.position[q],
                        candidates.velocity_map[q] * u_test + candidates.velocity_offset[q],
                        candidates.pressure_offset[q]});

    unsigned int count[5] = {0, 0, 0, 0, 0};
    for (const auto &a : actual)
      ++count[static_cast<int>(a.kind)];
    std::cout << "candidates " << candidates.size() << " (n_real " << candidates.n_real << ", n_local "
              << candidates.n_local << "):";
    for (const CandidateKind k : {CandidateKind::real, CandidateKind::wall_mirror, CandidateKind::corner_mirror,
                                  CandidateKind::circle_mirror, CandidateKind::periodic_image})
      std::cout << " " << kind_name(k) << " " << count[static_cast<int>(k)] << ";";
    std::cout << std::endl;

    // every candidate against the rules, as multisets
    std::vector<Entry> expected = expected_candidates(c, x, lo, hi);
    std::sort(expected.begin(), expected.end(), before);
    std::vector<Entry> sorted = actual;
    std::sort(sorted.begin(), sorted.end(), before);
    unsigned int mismatches = 0;
    for (unsigned int q = 0; q < std::max(sorted.size(), expected.size()); ++q)
      if (q >= sorted.size() || q >= expected.size() || !close(sorted[q], expected[q]))
        ++mismatches;
    std::cout << "all candidates against the rules: expected " << expected.size() << ", "
              << (mismatches == 0 ? "rule ok" : "FAILED, mismatches " + std::to_string(mismatches)) << std::endl;

    // the fields of the real candidates: identity maps, no offsets, normals zero, source itself
    unsigned int bad_real = 0;
    for (unsigned int q = 0; q < candidates.n_real; ++q)
      if (candidates.source[q] != q || candidates.kind[q] != CandidateKind::real || (actual[q].u - u_test).norm() > 0 ||
          candidates.pressure_offset[q] != 0)
        ++bad_real;
    // the normals of mirrors: unit, pointing from the mirror towards its source (towards the fluid)
    unsigned int bad_normal = 0;
    for (unsigned int q = candidates.n_real; q < candidates.size(); ++q)
      if (candidates.kind[q] == CandidateKind::wall_mirror || candidates.kind[q] == CandidateKind::corner_mirror)
        {
          const Vector2 towards = x[candidates.source[q]] - candidates.position[q];
          const Vector2 n       = candidates.normal[q];
          if (std::abs(n.norm() - 1) > 1e-12 || std::abs(n * towards - towards.norm()) > 1e-12)
            ++bad_normal;
        }
    std::cout << "real candidates carry their own values " << (bad_real == 0 ? "ok" : "FAILED")
              << "; mirror normals unit and towards the source " << (bad_normal == 0 ? "ok" : "FAILED") << std::endl;

    // no two candidates coincide; no mirror or image inside the fluid polygon
    unsigned int coincide = 0, inside = 0;
    for (unsigned int q = 0; q < candidates.size(); ++q)
      {
        for (unsigned int r = q + 1; r < candidates.size(); ++r)
          if ((candidates.position[q] - candidates.position[r]).norm() < 1e-9)
            ++coincide;
        if (q >= candidates.n_real)
          {
            const Point2 &p = candidates.position[q];
            if (g.inside_polygon(p) || (p[0] > 0 && p[0] < 1 && p[1] > 0 && p[1] < 1))
              ++inside;
          }
      }
    std::cout << "coinciding pairs " << coincide << ", mirrors or images inside the fluid " << inside << std::endl;

    // hand-picked particles
    for (const unsigned int s : c.picked)
      {
        std::cout << "particle " << s << " at " << fmt(x[s]) << ":" << std::endl;
        for (const auto &a : sorted)
          if (a.source == s && a.kind != CandidateKind::real)
            {
              bool ok = false;
              for (const auto &e : expected)
                ok = ok || close(a, e);
              std::cout << "  " << kind_name(a.kind) << " at " << fmt(a.x) << " u " << fmt(a.u) << " dp " << std::fixed
                        << std::setprecision(6) << a.dp << std::defaultfloat << " " << (ok ? "rule ok" : "rule FAILED")
                        << std::endl;
            }
      }
  }
} // namespace



int
main()
{
  const PatchType wall = PatchType::wall, periodic = PatchType::periodic;
  run({"channel: walls y = 0 (speed 0.5) and y = 1, periodic in x",
       {wall, periodic, wall, periodic},
       {0, 4, 0, 2},
       {0.5, 0, 0, 0},
       {0, 99, 35, 43}});
  run({"closed box: four walls, lid y = 1 moving with +1 along x (patch 3 speed -1)",
       {wall, wall, wall, wall},
       {0, 0, 0, 0},
       {0, 0, -1, 0},
       {0, 22, 23, 99}});
  run({"doubly periodic box", {periodic, periodic, periodic, periodic}, {3, 4, 1, 2}, {0, 0, 0, 0}, {0, 9, 44, 53}});
  return 0;
}
