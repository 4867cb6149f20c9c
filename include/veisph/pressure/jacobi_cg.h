// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_pressure_jacobi_cg_h
#define veisph_pressure_jacobi_cg_h

#include <deal.II/base/mpi.h>

#include <veisph/pressure/trilinos_forward.h>

#include <memory>

namespace veisph
{
  class MatrixFreeLaplacian;

  /** What JacobiCg::solve() did. */
  struct JacobiCgResult
  {
    unsigned int iterations = 0;
    /** |r| at the end. */
    double residual  = 0;
    bool   converged = false;
  };

  /**
   * Conjugate gradients with point Jacobi for the matrix-free PPE operator
   * A (+ sigma 1 mean(.) when sigma is not zero, the 'mean' null-space
   * treatment), with the vector operations of one iteration fused: besides
   * the product, one pass for p.Ap and sum(p) (one reduction), one for
   * x += alpha p, r -= alpha q, z = D^-1 r, r.z and r.r (one reduction),
   * and one for p = z + beta p; deal.II's SolverCG makes more passes and
   * reductions for the same iteration. It stops when |r| <= target (r the
   * recursively updated residual, as in deal.II's SolverCG) or after the
   * iteration limit. The work vectors are kept between solves.
   */
  class JacobiCg
  {
  public:
    JacobiCg();
    ~JacobiCg();

    /** Solve A x = b from the initial guess @p x. */
    JacobiCgResult
    solve(const MatrixFreeLaplacian &op, double sigma, unsigned int n_global_rows,
          dealii::TrilinosWrappers::MPI::Vector &x, const dealii::TrilinosWrappers::MPI::Vector &b, double target,
          unsigned int maximum_iterations, MPI_Comm communicator);

  private:
    struct Scratch;
    std::unique_ptr<Scratch> scratch;
  };
} // namespace veisph

#endif
