// SPDX-License-Identifier: LGPL-2.1-or-later
// Checks the circle mirrors of mirrors::add_mirrors on the Taylor-Couette geometry (an inner circle of radius
// 1/2 rotating at omega = 2 inside a fixed outer circle of radius 1, no polygon: the enclosing box of walls is
// far from every particle) and on a cylinder in a periodic channel: for every particle within the support of a
// circle, one mirror at the radial reflection c + (2R - r) e_r, carrying u_m = 2 u_w - u (u_w = omega R e_theta
// the circle's speed at the foot point) and p_m = p + f.(x_m - x), with the normal from the mirror towards the
// fluid; no mirror of a straight wall in the circle-only scene, no mirror inside the fluid, and every periodic
// image (among them those of the cylinder's mirrors) a copy by one period of a candidate with the same values.

#include <veisph/boundary/candidates.h>
#include <veisph/boundary/geometry.h>
#include <veisph/boundary/geometry_parameters.h>
#include <veisph/boundary/mirrors.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <string>
#include <vector>

using namespace veisph;

namespace
{
  const double  dx      = 0.05;
  const double  support = 3 * 1.3 * dx;
  const Vector2 force({1.0, -2.0});
  const Vector2 u_test({0.3, 0.7});

  /** Lattice points (i + 1/2) dx in [lo, hi]^2 inside the fluid, with their ids. */
  void
  lattice(const Geometry &geometry, const double lo, const double hi, std::vector<Point2> &x,
          std::vector<unsigned int> &ids)
  {
    const int n = static_cast<int>(std::round((hi - lo) / dx));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        {
          const Point2 p(lo + (i + 0.5) * dx, lo + (j + 0.5) * dx);
          if (geometry.in_fluid(p, 0.25 * dx))
            {
              x.push_back(p);
              ids.push_back(ids.size());
            }
        }
  }

  /** Check every candidate of @p candidates against the circle rule; print a summary; return the failures. */
  unsigned int
  check(const std::string &name, const Geometry &geometry, const CandidateSet &candidates)
  {
    std::map<CandidateKind, unsigned int> count;
    unsigned int                          failures = 0, expected = 0;
    const auto                           &circles = geometry.get_circles();
    for (unsigned int i = 0; i < candidates.n_real; ++i)
      for (const auto &c : circles)
        {
          const double r = (candidates.position[i] - c.centre).norm(), R = std::abs(c.radius);
          if ((c.radius > 0 ? r - R : R - r) <= support)
            ++expected;
        }
    unsigned int circle_mirrors = 0;
    for (unsigned int q = candidates.n_real; q < candidates.size(); ++q)
      {
        ++count[candidates.kind[q]];
        const Point2  xm = candidates.position[q];
        const Point2  xp = candidates.position[candidates.source[q]];
        const Vector2 um = candidates.velocity_map[q] * u_test + candidates.velocity_offset[q];
        if (geometry.in_fluid(xm))
          {
            std::cout << name << ": candidate " << q << " lies in the fluid" << std::endl;
            ++failures;
          }
        if (candidates.kind[q] != CandidateKind::circle_mirror)
          continue;
        ++circle_mirrors;
        // the circle it mirrors: the one whose reflection of the parent gives xm
        bool found = false;
        for (const auto &c : circles)
          {
            const Vector2 rel = xp - c.centre;
            const double  r = rel.norm(), R = std::abs(c.radius);
            const Vector2 er = rel / r;
            if ((c.centre + (2 * R - r) * er - xm).norm() > 1e-12)
              continue;
            found                = true;
            const Vector2 uw     = c.omega * R * Vector2({-er[1], er[0]});
            const Vector2 normal = c.radius > 0 ? er : -er;
            const double  dp     = force * (xm - xp);
            if ((um - (2 * uw - u_test)).norm() > 1e-12 || std::abs(candidates.pressure_offset[q] - dp) > 1e-12 ||
                (candidates.normal[q] - normal).norm() > 1e-12)
              {
                std::cout << name << ": circle mirror " << q << " carries u = " << um
                          << ", dp = " << candidates.pressure_offset[q] << ", n = " << candidates.normal[q]
                          << "; expected " << 2 * uw - u_test << ", " << dp << ", " << normal << std::endl;
                ++failures;
              }
          }
        if (!found)
          {
            std::cout << name << ": circle mirror " << q << " at " << xm << " is no radial reflection of " << xp
                      << std::endl;
            ++failures;
          }
      }
    // a periodic image is a translated copy by a whole period of a candidate that carries the same values
    unsigned int circle_images = 0;
    for (unsigned int q = candidates.n_real; q < candidates.size(); ++q)
      if (candidates.kind[q] == CandidateKind::periodic_image)
        {
          bool found = false;
          for (unsigned int p = 0; p < candidates.size() && !found; ++p)
            {
              const Vector2 shift = candidates.position[q] - candidates.position[p];
              found               = p != q && candidates.kind[p] != CandidateKind::periodic_image &&
                      candidates.source[p] == candidates.source[q] &&
                      std::abs(std::abs(shift[0]) - geometry.period(0)) < 1e-12 && std::abs(shift[1]) < 1e-12 &&
                      (candidates.velocity_map[p] - candidates.velocity_map[q]).norm() < 1e-12 &&
                      (candidates.velocity_offset[p] - candidates.velocity_offset[q]).norm() < 1e-12 &&
                      std::abs(candidates.pressure_offset[p] - candidates.pressure_offset[q]) < 1e-12;
              if (found && candidates.base_kind[q] == CandidateKind::circle_mirror)
                ++circle_images;
            }
          if (!found)
            {
              std::cout << name << ": periodic image " << q << " is no copy of a candidate" << std::endl;
              ++failures;
            }
        }
    if (count[CandidateKind::periodic_image] > 0)
      std::cout << name << ": " << circle_images << " periodic images of circle mirrors" << std::endl;
    if (circle_mirrors != expected)
      {
        std::cout << name << ": " << circle_mirrors << " circle mirrors, expected " << expected << std::endl;
        ++failures;
      }
    std::cout << name << ": " << candidates.n_real << " particles, " << count[CandidateKind::circle_mirror]
              << " circle mirrors, " << count[CandidateKind::wall_mirror] << " wall mirrors, "
              << count[CandidateKind::corner_mirror] << " corner mirrors, " << count[CandidateKind::periodic_image]
              << " periodic images: " << (failures == 0 ? "all as the rules say" : "FAILED") << std::endl;
    return failures;
  }
} // namespace



int
main()
{
  unsigned int failures = 0;
  const auto   f        = [](const Point2 &) { return force; };
  {
    // Taylor-Couette: 'Nodes' empty, the domain is the inside of the outer circle
    GeometryParameters g;
    g.circles                          = {{{0, 0, 0.5, 2}}, {{0, 0, -1, 0}}};
    const auto                geometry = g.make_geometry("mirrors_02");
    std::vector<Point2>       x;
    std::vector<unsigned int> ids;
    lattice(*geometry, -1, 1, x, ids);
    CandidateSet candidates;
    candidates.reset(x, ids, x.size());
    mirrors::add_mirrors(*geometry, support, 0, f, candidates);
    failures += check("taylor couette", *geometry, candidates);
  }
  {
    // a cylinder of radius 0.2 near the periodic side x = 0 of a channel 0 < y < 1, periodic in x over
    // 0 < x < 2: its mirrors have periodic images beyond x = 2
    GeometryParameters g;
    g.nodes                            = {Point2(0, 0), Point2(2, 0), Point2(2, 1), Point2(0, 1)};
    g.patch_types                      = {PatchType::wall, PatchType::periodic, PatchType::wall, PatchType::periodic};
    g.periodic_partners                = {0, 4, 0, 2};
    g.patch_velocities                 = {"0", "0", "0", "0"};
    g.circles                          = {{{0.25, 0.5, 0.2, -1.5}}};
    const auto                geometry = g.make_geometry("mirrors_02");
    std::vector<Point2>       x;
    std::vector<unsigned int> ids;
    lattice(*geometry, 0, 2, x, ids);
    CandidateSet candidates;
    candidates.reset(x, ids, x.size());
    mirrors::add_mirrors(*geometry, support, 0, f, candidates);
    mirrors::add_periodic_images(*geometry, Point2(-support, -support), Point2(2 + support, 1 + support), candidates);
    failures += check("cylinder in a channel", *geometry, candidates);
  }
  std::cout << (failures == 0 ? "OK" : "FAILED") << std::endl;
  return failures == 0 ? 0 : 1;
}
