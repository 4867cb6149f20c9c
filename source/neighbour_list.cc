// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/exceptions.h>

#include <veisph/neighbour_list.h>

#include <algorithm>
#include <cmath>

namespace veisph
{
  void
  NeighbourList::build(const CandidateSet &candidates, const Kernel &kernel, const double volume)
  {
    const unsigned int n_local = candidates.n_local;
    const double       support = kernel.support_radius();
    const double       s2      = support * support;

    start.assign(n_local + 1, 0);
    neighbour.clear();
    r.clear();
    W.clear();
    G.clear();
    if (n_local == 0)
      return;

    // bins of side 'support' over the bounding box of the owned particles,
    // extended by one support; candidates outside are never neighbours
    Point2 lo = candidates.position[0], hi = candidates.position[0];
    for (unsigned int i = 0; i < n_local; ++i)
      for (unsigned int d = 0; d < dim; ++d)
        {
          lo[d] = std::min(lo[d], candidates.position[i][d]);
          hi[d] = std::max(hi[d], candidates.position[i][d]);
        }
    for (unsigned int d = 0; d < dim; ++d)
      {
        lo[d] -= support;
        hi[d] += support;
      }
    const unsigned int nx = static_cast<unsigned int>((hi[0] - lo[0]) / support) + 1;
    const unsigned int ny = static_cast<unsigned int>((hi[1] - lo[1]) / support) + 1;
    AssertThrow(static_cast<double>(nx) * ny < 4e9, dealii::ExcMessage("Neighbour-search grid too large."));
    const double inv = 1.0 / support;

    const unsigned int n_cand = candidates.size();
    std::vector<unsigned int> bin_of(n_cand);
    bin_start.assign(nx * ny + 1, 0);
    const unsigned int outside = nx * ny;
    for (unsigned int c = 0; c < n_cand; ++c)
      {
        const Point2 &x = candidates.position[c];
        if (x[0] < lo[0] || x[0] > hi[0] || x[1] < lo[1] || x[1] > hi[1])
          {
            bin_of[c] = outside;
            continue;
          }
        const unsigned int bx = std::min(nx - 1, static_cast<unsigned int>((x[0] - lo[0]) * inv));
        const unsigned int by = std::min(ny - 1, static_cast<unsigned int>((x[1] - lo[1]) * inv));
        bin_of[c]             = bx + nx * by;
        ++bin_start[bin_of[c] + 1];
      }
    for (unsigned int b = 0; b < nx * ny; ++b)
      bin_start[b + 1] += bin_start[b];
    bin_entries.resize(bin_start[nx * ny]);
    {
      std::vector<unsigned int> fill(bin_start.begin(), bin_start.end() - 1);
      for (unsigned int c = 0; c < n_cand; ++c)
        if (bin_of[c] != outside)
          bin_entries[fill[bin_of[c]]++] = c;
    }

    for (unsigned int i = 0; i < n_local; ++i)
      {
        const Point2 &     xi = candidates.position[i];
        const unsigned int bx = bin_of[i] % nx;
        const unsigned int by = bin_of[i] / nx;
        scratch.clear();
        for (unsigned int yy = (by > 0 ? by - 1 : 0); yy <= std::min(ny - 1, by + 1); ++yy)
          for (unsigned int xx = (bx > 0 ? bx - 1 : 0); xx <= std::min(nx - 1, bx + 1); ++xx)
            {
              const unsigned int b = xx + nx * yy;
              for (unsigned int e = bin_start[b]; e < bin_start[b + 1]; ++e)
                {
                  const unsigned int j = bin_entries[e];
                  if (j == i)
                    continue;
                  const Vector2 rij = xi - candidates.position[j];
                  const double  d2  = rij.norm_square();
                  if (d2 <= s2 && d2 > 0)
                    scratch.emplace_back(candidates.key[j], j);
                }
            }
        std::sort(scratch.begin(), scratch.end());
        for (const auto &entry : scratch)
          {
            const unsigned int j    = entry.second;
            const Vector2      rij  = xi - candidates.position[j];
            const double       dist = rij.norm();
            neighbour.push_back(j);
            r.push_back(rij);
            W.push_back(kernel.value(dist));
            G.push_back((volume * kernel.derivative(dist) / dist) * rij);
          }
        start[i + 1] = neighbour.size();
      }
    Gc.resize(neighbour.size());
    L.resize(neighbour.size());
  }
} // namespace veisph
