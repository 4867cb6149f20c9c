// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/mpi.h>

#include <deal.II/lac/trilinos_vector.h>

#include <veisph/pressure/jacobi_cg.h>
#include <veisph/pressure/matrix_free_laplacian.h>

#include <array>
#include <cmath>

namespace veisph
{
  using namespace dealii;

  namespace
  {
    /** Both sums over all ranks in one reduction. */
    void
    sum_pair(const std::array<double, 2> &local, const MPI_Comm communicator, std::array<double, 2> &global)
    {
      const int ierr = MPI_Allreduce(local.data(), global.data(), 2, MPI_DOUBLE, MPI_SUM, communicator);
      AssertThrowMPI(ierr);
    }
  } // namespace

  struct JacobiCg::Scratch
  {
    TrilinosWrappers::MPI::Vector r, p, q;
    std::vector<double>           z, inverse_diagonal;
  };



  JacobiCg::JacobiCg()
    : scratch(std::make_unique<Scratch>())
  {}



  JacobiCg::~JacobiCg() = default;



  JacobiCgResult
  JacobiCg::solve(const MatrixFreeLaplacian &op, const double sigma, const unsigned int n_global_rows,
                  TrilinosWrappers::MPI::Vector &x, const TrilinosWrappers::MPI::Vector &b, const double target,
                  const unsigned int maximum_iterations, const MPI_Comm communicator)
  {
    JacobiCgResult     result;
    const unsigned int n = x.locally_owned_size();
    Scratch           &w = *scratch;
    op.inverse_diagonal_in_vector_order(w.inverse_diagonal);
    // the work vectors on b's partition (reallocated only when it changes)
    for (TrilinosWrappers::MPI::Vector *v : {&w.r, &w.p, &w.q})
      if (!v->trilinos_vector().Map().SameAs(b.trilinos_vector().Map()))
        v->reinit(b, true);
    w.z.resize(n);
    const std::vector<double>     &inverse_diagonal = w.inverse_diagonal;
    std::vector<double>           &z                = w.z;
    TrilinosWrappers::MPI::Vector &r = w.r, &p = w.p, &q = w.q;
    double *const                  xv      = x.begin();
    double *const                  rv      = r.begin();
    double *const                  pv      = p.begin();
    double *const                  qv      = q.begin();
    const double *const            bv      = b.begin();
    const double                   per_row = sigma / std::max(1u, n_global_rows);

    // r = b - (A x + sigma mean(x) 1), z = D^-1 r
    op.vmult(q, x);
    double x_sum = 0;
    for (unsigned int k = 0; k < n; ++k)
      x_sum += xv[k];
    const double          c0 = per_row * Utilities::MPI::sum(x_sum, communicator);
    std::array<double, 2> local{{0, 0}}, global;
    for (unsigned int k = 0; k < n; ++k)
      {
        rv[k] = bv[k] - (qv[k] + c0);
        z[k]  = inverse_diagonal[k] * rv[k];
        local[0] += rv[k] * z[k];
        local[1] += rv[k] * rv[k];
      }
    sum_pair(local, communicator, global);
    double rho      = global[0];
    result.residual = std::sqrt(global[1]);
    double p_sum    = 0;
    for (unsigned int k = 0; k < n; ++k)
      {
        pv[k] = z[k];
        p_sum += pv[k];
      }
    while (result.residual > target && result.iterations < maximum_iterations)
      {
        // q = A p (the constant part c added where q is used)
        op.vmult(q, p);
        local = {{0, p_sum}};
        for (unsigned int k = 0; k < n; ++k)
          local[0] += pv[k] * qv[k];
        sum_pair(local, communicator, global);
        const double c     = per_row * global[1];
        const double pq    = global[0] + c * global[1];
        const double alpha = rho / pq;
        local              = {{0, 0}};
        for (unsigned int k = 0; k < n; ++k)
          {
            xv[k] += alpha * pv[k];
            rv[k] -= alpha * (qv[k] + c);
            z[k] = inverse_diagonal[k] * rv[k];
            local[0] += rv[k] * z[k];
            local[1] += rv[k] * rv[k];
          }
        sum_pair(local, communicator, global);
        ++result.iterations;
        result.residual = std::sqrt(global[1]);
        if (!(std::isfinite(result.residual)))
          break;
        const double beta = global[0] / rho;
        rho               = global[0];
        p_sum             = 0;
        for (unsigned int k = 0; k < n; ++k)
          {
            pv[k] = z[k] + beta * pv[k];
            p_sum += pv[k];
          }
      }
    result.converged = result.residual <= target;
    return result;
  }
} // namespace veisph
