// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_pressure_matrix_free_laplacian_h
#define veisph_pressure_matrix_free_laplacian_h

#include <deal.II/base/mpi.h>

#include <veisph/boundary/candidates.h>
#include <veisph/pressure/trilinos_forward.h>
#include <veisph/sph/neighbour_list.h>
#include <veisph/sph/operators.h>

#include <memory>
#include <vector>


namespace veisph
{
  /**
   * The pressure Poisson operator applied straight from the neighbour list,
   * without a sparse matrix:
   * (A p)_i = sum_k L_k p_{s(k)} - (sum_k L_k) p_i over the pairs k of
   * particle i, where s(k) is the source particle of neighbour k (mirrors
   * and periodic images act through their parent, the particle's own ones
   * through the diagonal). This is the matrix PressureSolver assembles, row
   * by row, summed in pair order instead of column order; the pinned
   * particle's row is its diagonal only. Vectors are Trilinos vectors in the
   * solver's row numbering; the values of ghost particles are imported
   * before every product (an Epetra_Import from the owned rows to the rows
   * of all real particles, rebuilt in reinit()).
   *
   * Storage: per pair nothing if the weights are stored elsewhere
   * (NeighbourList::L) in the precision asked for, else 8 bytes (4 in
   * single precision; Morris weights formed once per step); per particle
   * about 32 bytes. The matrix costs 12 bytes per entry.
   */
  class MatrixFreeLaplacian
  {
  public:
    MatrixFreeLaplacian();
    ~MatrixFreeLaplacian();

    /**
     * Set up for the current pairs. @p rows: global row of every real
     * particle (owned first, then ghosts); @p offset: first owned row;
     * @p pinned: owned index of the pinned particle, or -1; @p owned_rows:
     * the solver vectors' partition; @p single_precision: keep the weights
     * in float (a copy if they are stored elsewhere in double; products,
     * sums and the diagonal stay double, and the diagonal is formed from the
     * rounded weights, so that rows still sum to zero). @p dirichlet
     * (nullptr: none): per real particle, 1 where the pressure is fixed to
     * 0: its row is the identity, and its value (and its mirrors') is taken
     * as 0 in the other rows, the column eliminated.
     */
    void
    reinit(const NeighbourList &nl, const operators::LaplacianWeights &weights, const CandidateSet &candidates,
           const std::vector<unsigned int> &rows, const unsigned int offset, const int pinned,
           const dealii::TrilinosWrappers::MPI::Vector &owned_rows, const bool single_precision = false,
           const std::vector<char> *dirichlet = nullptr);

    /** Weight L_k of pair @p k (valid after reinit()). */
    double
    weight(const std::size_t k) const
    {
      return stored_weights != nullptr ? (*stored_weights)[k] : own_weights[k];
    }

    /** dst = A src. */
    void
    vmult(dealii::TrilinosWrappers::MPI::Vector &dst, const dealii::TrilinosWrappers::MPI::Vector &src) const;

    /** Point Jacobi: dst = D^{-1} src with D the diagonal of A (own mirrors included). */
    void
    apply_jacobi(dealii::TrilinosWrappers::MPI::Vector &dst, const dealii::TrilinosWrappers::MPI::Vector &src) const;

    /** 1 / diagonal of the owned rows, indexed as the solver vectors' local entries. */
    void
    inverse_diagonal_in_vector_order(std::vector<double> &values) const;

    /** Sum of the diagonal entries of the owned rows. */
    double
    diagonal_sum() const;

  private:
    struct Implementation;
    std::unique_ptr<Implementation> impl;
    const PairWeights              *stored_weights = nullptr;
    PairWeights                     own_weights;
  };
} // namespace veisph

#endif
