// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_sph_neighbour_list_h
#define veisph_sph_neighbour_list_h

#include <veisph/boundary/candidates.h>
#include <veisph/core/types.h>
#include <veisph/sph/kernel.h>
#include <veisph/sph/pair_weights.h>

#include <cmath>
#include <memory>
#include <vector>

namespace veisph
{
  /**
   * Flat (CSR) neighbour lists of the owned particles over all candidates,
   * with the kernel quantities of each pair. Pairs of particle i are stored
   * in [start[i], start[i+1]), in a fixed scan of the 5x5 bins (of side half
   * the support) of a grid anchored at the origin and by candidate key within
   * a bin, so that every sum runs in the same order on any number of ranks.
   *
   * For a pair k = (i, j): offset(i, k) = x_i - x_j (recomputed from the
   * candidate positions, which must stay unchanged while the list is used),
   * dW = V W'(|r|)/|r| (so that the uncorrected kernel gradient times the
   * particle volume V is gradient(i, k) = dW r), the kernel value
   * kernel_value(i, k) = W(|r|) (recomputed: it is used twice per step), and, once
   * operators::compute_corrections() has run, the Bonet-Lok matrix B_i of
   * every owned particle (the corrected gradient B_i G is formed where it is
   * used) and L (the Laplacian weight: <lap phi>_i = sum_j L_ij (phi_j -
   * phi_i)). A pair costs 20 bytes (index 4, dW and L 8 each), or 12 with
   * the weights in single precision (set_single_precision()); storage is
   * kept between steps.
   */
  /**
   * An optional by-product of NeighbourList::build(): the particle-concentration
   * gradient of Fickian shifting with the tensile correction (Lind et al. 2012),
   * grad C_i = sum_j (1 + R (W_ij / W_ref)^n) V grad W_ij, formed while the
   * kernel is evaluated for the pairs anyway (a separate pair loop would
   * evaluate it again). V grad W_ij is taken as stored (dW, so in single
   * precision if the weights are).
   */
  struct ConcentrationGradient
  {
    /** R. */
    double tensile_coefficient = 0;
    /** n; 4 is evaluated as (q^2)^2, others with std::pow. */
    double tensile_exponent = 4;
    /** W_ref = W(dx). */
    double reference_value = 1;
    /** grad C of every owned particle (output). */
    std::vector<Vector2> value;
  };



  class NeighbourList
  {
  public:
    /**
     * Build from @p candidates: pairs (i, j) with i < n_local, j != i and
     * 0 < |x_i - x_j| <= support; with @p concentration_gradient, also
     * form its value for every owned particle.
     */
    void
    build(const CandidateSet &candidates, const Kernel &kernel, const double volume,
          ConcentrationGradient *concentration_gradient = nullptr);

    /** Store dW and L in single precision (see PairWeights); drops the list. */
    void
    set_single_precision(const bool single)
    {
      dW.set_single_precision(single);
      L.set_single_precision(single);
    }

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

    /** x_i - x_j of pair @p k of owned particle @p i. */
    Vector2
    offset(const unsigned int i, const std::size_t k) const
    {
      return (*position)[i] - (*position)[neighbour[k]];
    }

    /** Uncorrected kernel gradient times volume, V grad W(x_i - x_j), of pair @p k of particle @p i. */
    Vector2
    gradient(const unsigned int i, const std::size_t k) const
    {
      return dW[k] * offset(i, k);
    }

    /** W(|x_i - x_j|) of pair @p k of particle @p i, evaluated from the positions. */
    double
    kernel_value(const unsigned int i, const std::size_t k) const
    {
      return kernel_value(offset(i, k));
    }

    /** W(|r|) for the offset @p r of a pair (as build() evaluates it). */
    double
    kernel_value(const Vector2 &r) const
    {
      double w, dw;
      kernel->value_and_derivative(std::sqrt(r.norm_square()), w, dw);
      return w;
    }

    std::vector<std::size_t>  start;
    std::vector<unsigned int> neighbour;
    /** V W'(|r|)/|r| of every pair. */
    PairWeights dW;
    /** Bonet-Lok correction matrix of every owned particle. */
    std::vector<Matrix2> B;
    /** Laplacian weight of every pair (filled by operators::compute_corrections()). */
    PairWeights L;

  private:
    /** Bins of the search grid: a particle's neighbours lie within bin_reach bins in x and y. */
    static constexpr int bin_reach = 2;

    /**
     * Sort the candidates into bins of side support/2 on a grid anchored at
     * the origin (bin_of, bin_start, bin_entries), ordered by key within a
     * bin; bin_nx bins in x.
     */
    void
    bin_candidates(const CandidateSet &candidates, const double support);

    /** Reserve the pair arrays for the previous count plus a margin, or at the first build for a full support. */
    void
    reserve_pairs(const unsigned int n_local, const double s2, const double volume, const std::size_t previous_pairs);

    /** Bins of the search grid in x. */
    unsigned int bin_nx = 0;
    /** The candidate positions the list was built from. */
    const std::vector<Point2> *position = nullptr;
    /** The kernel the list was built with (a copy: it is small). */
    std::unique_ptr<Kernel>   kernel;
    std::vector<unsigned int> bin_of;
    std::vector<unsigned int> bin_start;
    std::vector<unsigned int> bin_entries;
    std::vector<unsigned int> fill;
    /** One particle's candidates within the support and their squared distances (build() scratch). */
    std::vector<unsigned int> hit;
    std::vector<double>       hit_d2;
  };
} // namespace veisph

#endif
