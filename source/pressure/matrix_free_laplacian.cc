// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/exceptions.h>

#include <deal.II/lac/trilinos_vector.h>

#include <veisph/pressure/interleaved_row_sums.h>
#include <veisph/pressure/matrix_free_laplacian.h>

#include <Epetra_Comm.h>
#include <Epetra_Import.h>
#include <Epetra_Map.h>
#include <Epetra_Vector.h>

#include <algorithm>
#include <array>

#if defined(__x86_64__) && defined(__GNUC__)
#  include <immintrin.h>
#  define VEISPH_HAVE_AVX2_KERNEL 1
#endif

namespace veisph
{
  using namespace dealii;

  struct MatrixFreeLaplacian::Implementation
  {
    const NeighbourList             *nl      = nullptr;
    const std::vector<unsigned int> *source  = nullptr;
    unsigned int                     n_local = 0;
    int                              pinned  = -1;
    /** Local vector index (row - offset) of every owned particle. */
    std::vector<unsigned int> local_row;
    /** -sum_k L_k of every owned particle (the pinned one: its diagonal). */
    std::vector<double> minus_sum;
    /** 1 / diagonal of every owned particle. */
    std::vector<double> inverse_diagonal;
    /** The real particles whose pressure is fixed to 0 (a column taken as 0), and the owned ones (identity rows). */
    std::vector<unsigned int> fixed_real, fixed_owned;
    /** Global rows the importer was built for. */
    std::vector<int> column_rows;
    /** First owned row, owned rows and global rows the importer was built for. */
    std::array<long long, 3> partition{{-1, -1, -1}};
    /**
     * Values of all candidates: the real particles' (owned, then ghosts)
     * imported by Epetra into the first entries (the Epetra vector is a view
     * of them), mirrors and images copied from their sources after the
     * import, so that the pair loop reads x[neighbour] directly.
     */
    std::vector<double> candidate_values;
    unsigned int        n_real = 0;
    /** Values of all real particles (owned, then ghosts), imported. */
    std::unique_ptr<Epetra_Map>    column_map;
    std::unique_ptr<Epetra_Import> importer;
    std::unique_ptr<Epetra_Vector> column;
  };



  namespace
  {
#ifdef VEISPH_HAVE_AVX2_KERNEL
    /** Four weights from @p w at @p k as doubles. */
    __attribute__((target("avx2"))) inline __m256d
    load_four(const double *w, const std::size_t k)
    {
      return _mm256_loadu_pd(w + k);
    }

    __attribute__((target("avx2"))) inline __m256d
    load_four(const float *w, const std::size_t k)
    {
      return _mm256_cvtps_pd(_mm_loadu_ps(w + k));
    }

    /**
     * x[nb[k]], ..., x[nb[k+3]]. The masked form with an explicit source:
     * GCC 12's _mm256_i32gather_pd leaves it undefined and warns.
     */
    __attribute__((target("avx2"))) inline __m256d
    gather_four(const double *x, const unsigned int *nb, const std::size_t k)
    {
      const __m128i index = _mm_loadu_si128(reinterpret_cast<const __m128i *>(nb + k));
      return _mm256_mask_i32gather_pd(_mm256_setzero_pd(), x, index, _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), 8);
    }

    /**
     * The row sums of the pair loop, s_i = sum_k w_k x[nb_k], with AVX2
     * gathers: per row two accumulators of four lanes over blocks of eight
     * pairs, then one block of four, the lanes reduced pairwise and the rest
     * of the row added in order. A fixed order per row, so the result does
     * not depend on the partition (only on the row's pairs); it differs from
     * the scalar order at round-off. store(i, s_i) is called for every row.
     * 20% faster than the four interleaved scalar rows of
     * interleaved_row_sums() (Taylor-Green, N = 1e4, doc/performance.md);
     * AVX-512 gathers of eight gave nothing more.
     */
    template <typename Weight, typename Store>
    __attribute__((target("avx2"))) void
    gathered_row_sums(const std::size_t *start, const unsigned int n_rows, const Weight *w, const unsigned int *nb,
                      const double *x, const Store &store)
    {
      for (unsigned int i = 0; i < n_rows; ++i)
        {
          std::size_t       k = start[i];
          const std::size_t e = start[i + 1];
          __m256d           a = _mm256_setzero_pd(), b = _mm256_setzero_pd();
          for (; k + 8 <= e; k += 8)
            {
              a = _mm256_add_pd(a, _mm256_mul_pd(load_four(w, k), gather_four(x, nb, k)));
              b = _mm256_add_pd(b, _mm256_mul_pd(load_four(w, k + 4), gather_four(x, nb, k + 4)));
            }
          if (k + 4 <= e)
            {
              a = _mm256_add_pd(a, _mm256_mul_pd(load_four(w, k), gather_four(x, nb, k)));
              k += 4;
            }
          const __m256d ab   = _mm256_add_pd(a, b);
          const __m128d half = _mm_add_pd(_mm256_castpd256_pd128(ab), _mm256_extractf128_pd(ab, 1));
          double        sum  = _mm_cvtsd_f64(_mm_add_sd(half, _mm_unpackhi_pd(half, half)));
          for (; k < e; ++k)
            sum += static_cast<double>(w[k]) * x[nb[k]];
          store(i, sum);
        }
    }

    /** Whether this processor has AVX2 (checked once). */
    bool
    have_avx2()
    {
      static const bool have = __builtin_cpu_supports("avx2");
      return have;
    }
#endif
  } // namespace



  MatrixFreeLaplacian::MatrixFreeLaplacian()
    : impl(std::make_unique<Implementation>())
  {}



  MatrixFreeLaplacian::~MatrixFreeLaplacian() = default;



  void
  MatrixFreeLaplacian::reinit(const NeighbourList &nl, const operators::LaplacianWeights &weights,
                              const CandidateSet &candidates, const std::vector<unsigned int> &rows,
                              const unsigned int offset, const int pinned,
                              const TrilinosWrappers::MPI::Vector &owned_rows, const bool single_precision,
                              const std::vector<char> *dirichlet)
  {
    Implementation    &d = *impl;
    const unsigned int n = nl.n_particles();
    d.nl                 = &nl;
    d.source             = &candidates.source;
    d.n_local            = n;
    d.pinned             = pinned;

    // the weights stored elsewhere are used in place unless a float copy is
    // asked for and they are double
    stored_weights = weights.stored;
    if (stored_weights != nullptr && single_precision && !stored_weights->is_single_precision())
      stored_weights = nullptr;
    if (stored_weights == nullptr)
      {
        const bool single = single_precision || nl.dW.is_single_precision();
        if (own_weights.is_single_precision() != single)
          own_weights.set_single_precision(single);
        if (own_weights.capacity() < nl.n_pairs())
          {
            // grow to the pair count plus a margin, not by reallocating (with
            // the old and the new array alive at once) whenever it grows
            own_weights.release();
            own_weights.reserve(nl.n_pairs() + nl.n_pairs() / 32);
          }
        own_weights.resize(nl.n_pairs());
      }
    else
      own_weights.release();
    // the own weights (formed, or copied from stored ones) are written in the
    // diagonal's loop below: one pass over the pairs
    const bool form_own = stored_weights == nullptr;
    // a copy the compiler keeps in registers: read through the reference,
    // the weights' parameters are loaded again after every store of a
    // weight (the store might alias them)
    const operators::LaplacianWeights pair_weight = weights;

    d.local_row.resize(n);
    d.minus_sum.resize(n);
    d.inverse_diagonal.resize(n);
    for (unsigned int i = 0; i < n; ++i)
      {
        d.local_row[i] = rows[i] - offset;
        double sum = 0, own = 0;
        for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
          {
            if (form_own)
              own_weights.set(k, pair_weight(nl, i, k));
            const double L = weight(k);
            sum -= L;
            if (candidates.source[nl.neighbour[k]] == i)
              own += L;
          }
        double diagonal = own + sum;
        if (static_cast<int>(i) == pinned)
          {
            if (diagonal == 0)
              diagonal = 1;
            sum = diagonal;
          }
        if (dirichlet != nullptr && (*dirichlet)[i])
          {
            diagonal = 1;
            sum      = 1;
          }
        d.minus_sum[i]        = sum;
        d.inverse_diagonal[i] = 1.0 / diagonal;
      }

    // the rows of all real particles, owned first, imported from the owned
    // rows; the importer is kept while these rows and the partition stay
    const Epetra_BlockMap         &row_map = owned_rows.trilinos_vector().Map();
    const std::array<long long, 3> partition{{offset, n, row_map.NumGlobalElements64()}};
    int same = d.importer != nullptr && partition == d.partition && d.column_rows.size() == rows.size() &&
               std::equal(rows.begin(), rows.end(), d.column_rows.begin());
    int all_same = 0;
    row_map.Comm().MinAll(&same, &all_same, 1);
    d.n_real = rows.size();
    d.fixed_real.clear();
    d.fixed_owned.clear();
    if (dirichlet != nullptr)
      for (unsigned int c = 0; c < d.n_real; ++c)
        if ((*dirichlet)[c])
          {
            d.fixed_real.push_back(c);
            if (c < n)
              d.fixed_owned.push_back(c);
          }
    AssertThrow(candidates.size() >= d.n_real, ExcInternalError());
    for (unsigned int c = 0; c < d.n_real; ++c)
      AssertThrow(candidates.source[c] == c, ExcMessage("The first candidates must be the real particles."));
    d.candidate_values.resize(candidates.size());
    if (!all_same)
      {
        d.column_rows.assign(rows.begin(), rows.end());
        d.partition = partition;
        d.importer.reset();
        d.column.reset();
        d.column_map = std::make_unique<Epetra_Map>(-1, static_cast<int>(d.column_rows.size()), d.column_rows.data(), 0,
                                                    row_map.Comm());
        d.importer   = std::make_unique<Epetra_Import>(*d.column_map, row_map);
      }
    // the Epetra vector views the first n_real candidate values: renew it when they moved
    if (!all_same || d.column == nullptr || d.column->Values() != d.candidate_values.data())
      d.column = std::make_unique<Epetra_Vector>(View, *d.column_map, d.candidate_values.data());
  }



  void
  MatrixFreeLaplacian::vmult(TrilinosWrappers::MPI::Vector &dst, const TrilinosWrappers::MPI::Vector &src) const
  {
    Implementation &d    = *impl; // the candidate values are scratch
    const int       ierr = d.column->Import(src.trilinos_vector(), *d.importer, Insert);
    AssertThrow(ierr == 0, ExcTrilinosError(ierr));
    double *const values = d.candidate_values.data();
    // the eliminated columns (Dirichlet rows): their values, and so their mirrors', taken as 0
    for (const unsigned int c : d.fixed_real)
      values[c] = 0;
    for (std::size_t c = d.n_real; c < d.candidate_values.size(); ++c)
      values[c] = values[(*d.source)[c]];
    const double        *x  = values;
    double              *y  = dst.begin();
    const NeighbourList &nl = *d.nl;
    const unsigned int  *nb = nl.neighbour.data();
    // one dispatch on the weights' storage precision, outside the pair loop
    const auto store = [&](const unsigned int i, const double sum) {
      y[d.local_row[i]] = (static_cast<int>(i) == d.pinned ? 0.0 : sum) + d.minus_sum[i] * x[i];
    };
    // the gathers take signed 32-bit indices
    const bool gather_indices_fit = d.candidate_values.size() < (std::size_t(1) << 31);
    (stored_weights != nullptr ? *stored_weights : own_weights).visit([&](const auto *w) {
#ifdef VEISPH_HAVE_AVX2_KERNEL
      if (have_avx2() && gather_indices_fit)
        {
          gathered_row_sums(nl.start.data(), d.n_local, w, nb, x, store);
          return;
        }
#endif
      (void)gather_indices_fit;
      interleaved_row_sums(
        nl.start.data(), d.n_local, [&](const std::size_t k) { return static_cast<double>(w[k]) * x[nb[k]]; }, store);
    });
    // the Dirichlet rows: the identity
    const double *s = src.begin();
    for (const unsigned int i : d.fixed_owned)
      y[d.local_row[i]] = s[d.local_row[i]];
  }



  void
  MatrixFreeLaplacian::apply_jacobi(TrilinosWrappers::MPI::Vector &dst, const TrilinosWrappers::MPI::Vector &src) const
  {
    const Implementation &d = *impl;
    const double         *x = src.begin();
    double               *y = dst.begin();
    for (unsigned int i = 0; i < d.n_local; ++i)
      y[d.local_row[i]] = d.inverse_diagonal[i] * x[d.local_row[i]];
  }



  void
  MatrixFreeLaplacian::inverse_diagonal_in_vector_order(std::vector<double> &values) const
  {
    const Implementation &d = *impl;
    values.resize(d.n_local);
    for (unsigned int i = 0; i < d.n_local; ++i)
      values[d.local_row[i]] = d.inverse_diagonal[i];
  }



  double
  MatrixFreeLaplacian::diagonal_sum() const
  {
    double sum = 0;
    for (const double inverse : impl->inverse_diagonal)
      sum += 1.0 / inverse;
    return sum;
  }
} // namespace veisph
