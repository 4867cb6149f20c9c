// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_pressure_interleaved_row_sums_h
#define veisph_pressure_interleaved_row_sums_h

#include <algorithm>

namespace veisph
{
  /**
   * The row sums of a CSR-like layout: s_i = sum of term(k) over k in
   * [start[i], start[i+1]), each row summed from zero in storage order, and
   * store(i, s_i) called for every row. Four rows are summed at a time so
   * that their sums form independent dependency chains (a single running sum
   * is latency bound); the result is bitwise that of one row at a time.
   * Used by the PPE mat-vecs (assembled and matrix-free).
   */
  template <typename Index, typename Term, typename Store>
  inline void
  interleaved_row_sums(const Index *start, const unsigned int n_rows, const Term &term, const Store &store)
  {
    unsigned int i = 0;
    for (; i + 4 <= n_rows; i += 4)
      {
        const Index b0 = start[i], b1 = start[i + 1], b2 = start[i + 2], b3 = start[i + 3], e3 = start[i + 4];
        const Index n  = std::min(std::min(b1 - b0, b2 - b1), std::min(b3 - b2, e3 - b3));
        double      s0 = 0, s1 = 0, s2 = 0, s3 = 0;
        for (Index k = 0; k < n; ++k)
          {
            s0 += term(b0 + k);
            s1 += term(b1 + k);
            s2 += term(b2 + k);
            s3 += term(b3 + k);
          }
        for (Index k = b0 + n; k < b1; ++k)
          s0 += term(k);
        for (Index k = b1 + n; k < b2; ++k)
          s1 += term(k);
        for (Index k = b2 + n; k < b3; ++k)
          s2 += term(k);
        for (Index k = b3 + n; k < e3; ++k)
          s3 += term(k);
        store(i, s0);
        store(i + 1, s1);
        store(i + 2, s2);
        store(i + 3, s3);
      }
    for (; i < n_rows; ++i)
      {
        double s = 0;
        for (Index k = start[i]; k < start[i + 1]; ++k)
          s += term(k);
        store(i, s);
      }
  }
} // namespace veisph

#endif
