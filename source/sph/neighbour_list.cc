// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/exceptions.h>

#include <veisph/sph/neighbour_list.h>

#include <algorithm>
#include <cmath>

namespace veisph
{
  void
  NeighbourList::build(const CandidateSet &candidates, const Kernel &kernel, const double volume,
                       ConcentrationGradient *concentration_gradient)
  {
    constexpr int      reach   = bin_reach;
    const unsigned int n_local = candidates.n_local;
    const double       support = kernel.support_radius();
    const double       s2      = support * support;

    const std::size_t previous_pairs = neighbour.size();
    position                         = &candidates.position;
    this->kernel                     = std::make_unique<Kernel>(kernel);
    start.assign(n_local + 1, 0);
    if (concentration_gradient != nullptr)
      concentration_gradient->value.assign(n_local, Vector2());
    neighbour.clear();
    dW.clear();
    if (n_local == 0)
      return;

    bin_candidates(candidates, support);
    reserve_pairs(n_local, s2, volume, previous_pairs);
    const unsigned int nx = bin_nx;
    // Per particle, the candidates of the 5x5 bins within the support are
    // first compacted without a branch (about half of them pass, so a
    // branch on the distance would be mispredicted often), in scan order;
    // then the kernel is evaluated for those only.
    for (unsigned int i = 0; i < n_local; ++i)
      {
        const Point2      &xi = candidates.position[i];
        const unsigned int bx = bin_of[i] % nx;
        const unsigned int by = bin_of[i] / nx;
        unsigned int       m  = 0;
        for (unsigned int yy = by - reach; yy <= by + reach; ++yy)
          {
            const unsigned int row   = nx * yy;
            const unsigned int first = bin_start[row + bx - reach], last = bin_start[row + bx + reach + 1];
            if (hit.size() < m + (last - first))
              {
                hit.resize(2 * (m + (last - first)));
                hit_d2.resize(hit.size());
              }
            // the five bins of a row are contiguous in bin_entries
            for (unsigned int e = first; e < last; ++e)
              {
                const unsigned int j   = bin_entries[e];
                const Vector2      rij = xi - candidates.position[j];
                const double       d2  = rij.norm_square();
                hit[m]                 = j;
                hit_d2[m]              = d2;
                m += static_cast<unsigned int>((d2 <= s2) & (d2 > 0));
              }
          }
        const std::size_t begin = neighbour.size();
        neighbour.insert(neighbour.end(), hit.begin(), hit.begin() + m);
        dW.resize(begin + m);
        Vector2 gc;
        for (unsigned int q = 0; q < m; ++q)
          {
            const double dist = std::sqrt(hit_d2[q]);
            double       w, dw;
            kernel.value_and_derivative(dist, w, dw);
            dW.set(begin + q, volume * dw / dist);
            if (concentration_gradient != nullptr)
              {
                const ConcentrationGradient &c = *concentration_gradient;
                const Vector2                r = xi - candidates.position[hit[q]];
                const double                 s = w / c.reference_value;
                const double sn = c.tensile_exponent == 4.0 ? (s * s) * (s * s) : std::pow(s, c.tensile_exponent);
                gc += (1.0 + c.tensile_coefficient * sn) * (dW[begin + q] * r);
              }
          }
        if (concentration_gradient != nullptr)
          concentration_gradient->value[i] = gc;
        start[i + 1] = neighbour.size();
      }
    // Release only a large excess (the first build's estimate): a shrink
    // copies the arrays, so that for a moment both copies are held, and
    // repeated shrinks and re-growths under small changes of the pair count
    // raised the peak memory of a running simulation.
    if (neighbour.capacity() > neighbour.size() + neighbour.size() / 4)
      {
        neighbour.shrink_to_fit();
        dW.shrink_to_fit();
      }
    B.resize(n_local);
  }


  void
  NeighbourList::bin_candidates(const CandidateSet &candidates, const double support)
  {
    constexpr int reach = bin_reach;
    // Bins of side support/2 on a grid anchored at the origin, so that the
    // bins around a particle are the same on every rank; within a bin the
    // candidates are ordered by key. Scanning the 5x5 bins in a fixed order
    // then visits neighbours in a partition-independent order. (Half-support
    // bins test about 6.25 s^2 of area per particle for the pi s^2 that hold
    // its neighbours, against 9 s^2 with bins of side s.)
    Point2 lo, hi;
    candidates.owned_bounding_box(0, lo, hi);
    const double inv = reach / support;
    long         b_lo[2], b_hi[2];
    for (unsigned int d = 0; d < dim; ++d)
      {
        b_lo[d] = static_cast<long>(std::floor(lo[d] * inv)) - reach;
        b_hi[d] = static_cast<long>(std::floor(hi[d] * inv)) + reach;
      }
    bin_nx                = b_hi[0] - b_lo[0] + 1;
    const unsigned int nx = bin_nx;
    const unsigned int ny = b_hi[1] - b_lo[1] + 1;
    AssertThrow(static_cast<double>(nx) * ny < 4e9, dealii::ExcMessage("Neighbour-search grid too large."));

    const unsigned int n_cand  = candidates.size();
    const unsigned int outside = nx * ny;
    bin_of.resize(n_cand);
    bin_start.assign(nx * ny + 1, 0);
    for (unsigned int c = 0; c < n_cand; ++c)
      {
        const Point2 &x  = candidates.position[c];
        const long    bx = static_cast<long>(std::floor(x[0] * inv)) - b_lo[0];
        const long    by = static_cast<long>(std::floor(x[1] * inv)) - b_lo[1];
        if (bx < 0 || by < 0 || bx >= static_cast<long>(nx) || by >= static_cast<long>(ny))
          {
            bin_of[c] = outside;
            continue;
          }
        bin_of[c] = bx + nx * by;
        ++bin_start[bin_of[c] + 1];
      }
    for (unsigned int b = 0; b < nx * ny; ++b)
      bin_start[b + 1] += bin_start[b];
    bin_entries.resize(bin_start[nx * ny]);
    {
      fill.assign(bin_start.begin(), bin_start.end() - 1);
      for (unsigned int c = 0; c < n_cand; ++c)
        if (bin_of[c] != outside)
          bin_entries[fill[bin_of[c]]++] = c;
      for (unsigned int b = 0; b < nx * ny; ++b)
        std::sort(bin_entries.begin() + bin_start[b], bin_entries.begin() + bin_start[b + 1],
                  [&](const unsigned int a, const unsigned int c) { return candidates.key[a] < candidates.key[c]; });
    }
  }



  void
  NeighbourList::reserve_pairs(const unsigned int n_local, const double s2, const double volume,
                               const std::size_t previous_pairs)
  {
    // Reserve for the previous count plus a margin, or at the first build for
    // a full support (pi s^2 / V neighbours; mirrors fill it at walls), so
    // that push_back rarely doubles the capacity (if it does, or the first
    // estimate was too generous, the excess is released below).
    {
      const double      full     = 3.14159265358979 * s2 / volume;
      const std::size_t estimate = std::size_t(n_local) * static_cast<std::size_t>(full + 2);
      const std::size_t wanted   = previous_pairs > 0 ? previous_pairs + previous_pairs / 32 : estimate;
      neighbour.reserve(wanted);
      dW.reserve(wanted);
    }
  }
} // namespace veisph
