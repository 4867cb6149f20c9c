// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_neighbour_list_h
#define veisph_neighbour_list_h

#include <veisph/candidates.h>
#include <veisph/kernel.h>
#include <veisph/types.h>

#include <vector>

namespace veisph
{
  /**
   * Flat (CSR) neighbour lists of the owned particles over all candidates,
   * with the kernel quantities of each pair. Pairs of particle i are stored
   * in [start[i], start[i+1]), in a fixed scan of the 3x3 bins of a grid
   * anchored at the origin and by candidate key within a bin, so that every
   * sum runs in the same order on any number of ranks.
   *
   * For a pair (i, j): r = x_i - x_j, W = W(|r|), G = V dW/dr r/|r| (the
   * uncorrected kernel gradient times the particle volume V), and, once
   * operators::compute_corrections() has run, the Bonet-Lok matrix B_i of
   * every owned particle (the corrected gradient B_i G is formed where it is
   * used, which saves 16 bytes per pair) and L (the Laplacian weight:
   * <lap phi>_i = sum_j L_ij (phi_j - phi_i)). Storage is kept between steps.
   */
  class NeighbourList
  {
  public:
    /**
     * Build from @p candidates: pairs (i, j) with i < n_local, j != i and
     * 0 < |x_i - x_j| <= support.
     */
    void
    build(const CandidateSet &candidates, const Kernel &kernel, const double volume);

    unsigned int
    n_particles() const
    {
      return start.empty() ? 0 : start.size() - 1;
    }

    std::size_t
    n_pairs() const
    {
      return neighbour.size();
    }

    std::vector<std::size_t>  start;
    std::vector<unsigned int> neighbour;
    std::vector<Vector2>      r;
    std::vector<double>       W;
    std::vector<Vector2>      G;
    /** Bonet-Lok correction matrix of every owned particle. */
    std::vector<Matrix2>      B;
    std::vector<double>       L;

  private:
    std::vector<unsigned int> bin_of;
    std::vector<unsigned int> bin_start;
    std::vector<unsigned int> bin_entries;
    std::vector<unsigned int> fill;
  };
} // namespace veisph

#endif
