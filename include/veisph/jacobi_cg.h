// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_jacobi_cg_h
#define veisph_jacobi_cg_h

#include <deal.II/base/mpi.h>

#include <vector>

namespace dealii
{
  namespace TrilinosWrappers
  {
    namespace MPI
    {
      class Vector;
    }
  } // namespace TrilinosWrappers
} // namespace dealii

namespace veisph
{
  class MatrixFreeLaplacian;

  /**
   * Conjugate gradients with point Jacobi for the matrix-free PPE operator
   * A (+ sigma 1 mean(.) when @p sigma is not zero, the 'mean' null-space
   * treatment), with the vector operations of one iteration fused into two
   * passes over the owned rows and two reductions: after the product,
   * p.Ap and sum(p) together; after the update x += alpha p, r -= alpha q,
   * z = D^-1 r, the sums r.z and r.r together. deal.II's SolverCG makes
   * seven passes and four reductions for the same iteration. It stops when
   * |r| <= @p target (r the recursively updated residual, as deal.II's
   * SolverCG) or after @p maximum_iterations.
   */
  struct JacobiCgResult
  {
    unsigned int iterations = 0;
    /** |r| at the end. */
    double       residual = 0;
    bool         converged = false;
  };

  JacobiCgResult
  jacobi_cg(const MatrixFreeLaplacian &op, double sigma, unsigned int n_global_rows,
            dealii::TrilinosWrappers::MPI::Vector &x, const dealii::TrilinosWrappers::MPI::Vector &b,
            double target, unsigned int maximum_iterations, MPI_Comm communicator);
} // namespace veisph

#endif
