// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_sph_pair_weights_h
#define veisph_sph_pair_weights_h

#include <cstddef>
#include <vector>

namespace veisph
{
  /**
   * One kernel weight per neighbour pair (NeighbourList::dW, the Laplacian
   * weights NeighbourList::L), stored in double or, to halve the storage and
   * the memory traffic of the pair loops, in single precision
   * ('Discretisation/Pair weight precision'). Weights are always formed and
   * summed in double precision; in single precision only the stored value is
   * rounded (relative change at most 6e-8 per weight).
   *
   * The precision is a run-time choice, so element access branches on it;
   * the branch is the same for every pair and predicted. Loops that matter
   * (the matrix-free PPE product) dispatch once with visit() on the raw
   * arrays instead.
   */
  class PairWeights
  {
  public:
    /** Choose the storage precision; drops the stored weights. */
    void
    set_single_precision(const bool single)
    {
      single_precision = single;
      release();
    }

    bool
    is_single_precision() const
    {
      return single_precision;
    }

    std::size_t
    size() const
    {
      return single_precision ? single.size() : full.size();
    }

    std::size_t
    capacity() const
    {
      return single_precision ? single.capacity() : full.capacity();
    }

    /** Weight @p k. */
    double
    operator[](const std::size_t k) const
    {
      return single_precision ? static_cast<double>(single[k]) : full[k];
    }

    /** Set weight @p k to @p value (rounded in single precision). */
    void
    set(const std::size_t k, const double value)
    {
      if (single_precision)
        single[k] = static_cast<float>(value);
      else
        full[k] = value;
    }

    void
    push_back(const double value)
    {
      if (single_precision)
        single.push_back(static_cast<float>(value));
      else
        full.push_back(value);
    }

    void
    clear()
    {
      single.clear();
      full.clear();
    }

    void
    reserve(const std::size_t n)
    {
      if (single_precision)
        single.reserve(n);
      else
        full.reserve(n);
    }

    void
    resize(const std::size_t n)
    {
      if (single_precision)
        single.resize(n);
      else
        full.resize(n);
    }

    void
    shrink_to_fit()
    {
      single.shrink_to_fit();
      full.shrink_to_fit();
    }

    /** Free the storage (size and capacity 0). */
    void
    release()
    {
      std::vector<float>().swap(single);
      std::vector<double>().swap(full);
    }

    /** Call @p f with a pointer to the stored array (const float * or const double *). */
    template <typename F>
    void
    visit(F &&f) const
    {
      if (single_precision)
        f(single.data());
      else
        f(full.data());
    }

  private:
    bool                single_precision = false;
    std::vector<float>  single;
    std::vector<double> full;
  };
} // namespace veisph

#endif
