// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/index_set.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <deal.II/lac/solver_bicgstab.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>

#include <veisph/pressure/interleaved_row_sums.h>
#include <veisph/pressure/jacobi_cg.h>
#include <veisph/pressure/matrix_free_laplacian.h>
#include <veisph/pressure/pressure_solver.h>

#include <Epetra_CrsMatrix.h>
#include <Epetra_Import.h>
#include <Epetra_Vector.h>

#include <algorithm>
#include <limits>

namespace veisph
{
  using namespace dealii;

  namespace
  {
    /**
     * y = A x for a TrilinosWrappers::SparseMatrix with optimised Epetra
     * storage, computed from Epetra's own CRS arrays. Each row is summed in
     * Epetra's storage order starting from zero, as Epetra's kernel
     * (epetra_dcrsmv) does, so the result is bitwise identical to
     * Epetra_CrsMatrix::Multiply(); four rows are summed at a time
     * (interleaved_row_sums(); Epetra's single running sum is latency
     * bound). Off-rank columns are imported into a
     * column-map vector first, as Epetra does.
     */
    class InterleavedRowOperator
    {
    public:
      /** Take the CRS arrays (and the importer) of @p matrix; call after every structure change. */
      void
      reinit(const TrilinosWrappers::SparseMatrix &matrix)
      {
        epetra = &matrix.trilinos_matrix();
        AssertThrow(epetra->StorageOptimized(), ExcMessage("PPE matrix storage is not optimised."));
        epetra->ExtractCrsDataPointers(row_pointer, column, value);
        n_rows = epetra->NumMyRows();
        if (epetra->Importer() != nullptr)
          column_vector = std::make_unique<Epetra_Vector>(epetra->ColMap());
        else
          column_vector.reset();
      }

      void
      vmult(TrilinosWrappers::MPI::Vector &dst, const TrilinosWrappers::MPI::Vector &src) const
      {
        const double *x = src.begin();
        if (column_vector)
          {
            const int ierr = column_vector->Import(*src.trilinos_vector()(0), *epetra->Importer(), Insert);
            AssertThrow(ierr == 0, ExcTrilinosError(ierr));
            x = column_vector->Values();
          }
        double *      y = dst.begin();
        const int *   c = column;
        const double *v = value;
        interleaved_row_sums(
          row_pointer, n_rows, [&](const int k) { return v[k] * x[c[k]]; },
          [&](const unsigned int i, const double sum) { y[i] = sum; });
      }

    private:
      const Epetra_CrsMatrix *       epetra      = nullptr;
      int *                          row_pointer = nullptr;
      int *                          column      = nullptr;
      double *                       value       = nullptr;
      int                            n_rows      = 0;
      std::unique_ptr<Epetra_Vector> column_vector;
    };
  } // namespace



  struct PressureSolver::Implementation
  {
    MPI_Comm                         communicator;
    PressureSolverParameters         parameters;
    TrilinosWrappers::SparseMatrix   matrix;
    InterleavedRowOperator           matrix_operator;
    MatrixFreeLaplacian              matrix_free_operator;
    /** CG for the matrix-free operator with Jacobi ('Method = cg'). */
    JacobiCg                         jacobi_cg;
    /** The owned rows of the current partition. */
    IndexSet                         owned;
    TrilinosWrappers::MPI::Vector    solution, rhs, residual;
    TrilinosWrappers::PreconditionJacobi jacobi;
    TrilinosWrappers::PreconditionAMG    amg;
    /** Whether the AMG hierarchy must be rebuilt before the next solve. */
    bool                                 amg_stale = true;
    /** Iterations of the first solve after the last AMG build. */
    unsigned int                         amg_fresh_iterations = 0;
    /** Whether a matrix exists for the current row partition. */
    bool                                 have_structure = false;
    /** Whether the vectors exist for the current row partition. */
    bool                                 have_vectors = false;
    unsigned int                         previous_offset = 0, previous_n_global = 0;
    unsigned int                         n_structure_rebuilds = 0;

    // Assembly scratch, kept between steps; the values go straight from the
    // pair loop into Epetra's storage (no per-entry arrays).
    std::vector<double>       rhs_values;
    /** Epetra local column of every real particle in the current matrix (-1: none). */
    std::vector<int>          column_of_real;
    /**
     * Per local column while its row is filled: -1 (not in the row), p >= 0
     * (at position p, not yet used) or -(p + 2) (at position p, used).
     */
    std::vector<int>          position_of_column;
    std::vector<types::global_dof_index> sorted_columns;
  };



  PressureSolver::PressureSolver(const MPI_Comm comm, const PressureSolverParameters &parameters)
    : impl(std::make_unique<Implementation>())
  {
    impl->communicator = comm;
    impl->parameters   = parameters;
  }



  PressureSolver::~PressureSolver() = default;



  PressureSolver::Result
  PressureSolver::solve(const NeighbourList &nl, const operators::LaplacianWeights &weights, const CandidateSet &candidates, const std::vector<unsigned int> &rows,
                        const std::vector<unsigned int> &ids, const std::vector<double> &b, const bool pin,
                        std::vector<double> &pressure, TimerOutput &timer)
  {
    const unsigned int n_local  = nl.n_particles();
    const unsigned int n_global = Utilities::MPI::sum(n_local, impl->communicator);
    unsigned int       offset   = std::numeric_limits<unsigned int>::max();
    for (unsigned int i = 0; i < n_local; ++i)
      offset = std::min(offset, rows[i]);
    if (n_local == 0)
      offset = 0;
    Result             result;

    // The particle with the smallest global id sets the constant: its row
    // is pinned to p = 0 ('pin'), or the solution of the regularised system is
    // shifted to p = 0 there ('mean').
    // (AMG always pins: ML's coarse levels need a regular matrix.)
    const bool fix_mean =
      pin && impl->parameters.null_space == NullSpace::mean && impl->parameters.preconditioner != Preconditioner::amg;
    unsigned int local_min = std::numeric_limits<unsigned int>::max();
    for (unsigned int i = 0; i < n_local; ++i)
      local_min = std::min(local_min, ids[i]);
    const unsigned int gauge_id  = pin ? Utilities::MPI::min(local_min, impl->communicator) :
                                         std::numeric_limits<unsigned int>::max();
    const unsigned int pinned_id = fix_mean ? std::numeric_limits<unsigned int>::max() : gauge_id;

    {
      TimerOutput::Scope scope(timer, "pressure assembly");
      Implementation &   d      = *impl;
      const unsigned int n_real = rows.size();
      d.rhs_values.resize(n_local);
      const bool use_matrix = !d.parameters.matrix_free || d.parameters.preconditioner == Preconditioner::amg;

      // the vectors (and any matrix) follow the row partition
      // (decided together: the reinit below is collective, and another
      // rank's count may change while this rank's offset stays)
      const int partition_changed = Utilities::MPI::max(
        (!d.have_vectors || offset != d.previous_offset || n_global != d.previous_n_global) ? 1 : 0, d.communicator);
      if (partition_changed)
        {
          d.owned = IndexSet(n_global);
          d.owned.add_range(offset, offset + n_local);
          d.owned.compress();
          d.rhs.reinit(d.owned, d.communicator);
          d.solution.reinit(d.owned, d.communicator);
          d.residual.reinit(d.owned, d.communicator);
          d.have_vectors      = true;
          d.previous_offset   = offset;
          d.previous_n_global = n_global;
          d.have_structure    = false;
        }

      // Fill the current matrix: row i has -sum_k L_k on the diagonal and
      // L_k added into the column of the source particle of neighbour k
      // (mirrors and periodic images merge into their parent's entry, the
      // particle's own ones into the diagonal); a neighbour's known pressure
      // offset moves to the right-hand side. The pinned particle's row keeps
      // only its diagonal (its own mirrors plus -sum L, or 1 if that is
      // zero) and a zero right-hand side. Returns false if an entry is
      // missing from the structure, or (AMG) if the structure holds more
      // entries than the row needs: AMG's aggregation sees the graph, while
      // with Jacobi a superset is allowed (a stored zero changes neither the
      // products, which Epetra and the operator above sum in storage order,
      // nor the diagonal).
      const bool superset_allowed = d.parameters.preconditioner != Preconditioner::amg;
      const auto fill_values      = [&]() -> bool {
        const Epetra_CrsMatrix &A = d.matrix.trilinos_matrix();
        int *                   ptr;
        int *                   ind;
        double *                val;
        A.ExtractCrsDataPointers(ptr, ind, val);
        const Epetra_Map &col_map = A.ColMap();
        d.column_of_real.resize(n_real);
        for (unsigned int c = 0; c < n_real; ++c)
          d.column_of_real[c] = col_map.LID(static_cast<int>(rows[c]));
        d.position_of_column.assign(col_map.NumMyElements(), -1);
        std::fill(val, val + ptr[A.NumMyRows()], 0.0);
        for (unsigned int i = 0; i < n_local; ++i)
          {
            const int r = rows[i] - offset;
            for (int e = ptr[r]; e < ptr[r + 1]; ++e)
              d.position_of_column[ind[e]] = e;
            const auto unmark = [&]() {
              for (int e = ptr[r]; e < ptr[r + 1]; ++e)
                d.position_of_column[ind[e]] = -1;
            };
            const int own = d.column_of_real[i] < 0 ? -1 : d.position_of_column[d.column_of_real[i]];
            if (own < 0)
              {
                unmark();
                return false;
              }
            d.position_of_column[d.column_of_real[i]] = -(own + 2);
            int          n_used = 1;
            const bool   pinned = ids[i] == pinned_id;
            double       rhs_i  = b[i];
            double       diag   = 0;
            for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
              {
                const unsigned int c = nl.neighbour[k];
                const unsigned int s = candidates.source[c];
                const double       L = weights(nl, i, k);
                diag -= L;
                rhs_i -= L * candidates.pressure_offset[c];
                if (pinned && s != i)
                  continue;
                const int col = d.column_of_real[s];
                int       p   = col < 0 ? -1 : d.position_of_column[col];
                if (p == -1)
                  {
                    unmark();
                    return false;
                  }
                if (p >= 0)
                  {
                    d.position_of_column[col] = -(p + 2);
                    ++n_used;
                  }
                else
                  p = -p - 2;
                val[p] += L;
              }
            val[own] += diag;
            if (pinned)
              {
                if (val[own] == 0)
                  val[own] = 1;
                rhs_i = 0;
              }
            d.rhs_values[i] = rhs_i;
            unmark();
            if (!superset_allowed && n_used != ptr[r + 1] - ptr[r])
              return false;
          }
        return true;
      };

      int changed = use_matrix && !d.have_structure ? 1 : 0;
      if (use_matrix && !changed)
        changed = fill_values() ? 0 : 1;
      changed = Utilities::MPI::max(changed, d.communicator);
      if (use_matrix && changed)
        {
          // release the old matrix (and the AMG hierarchy that refers to
          // it) first, so that the old and the new one never coexist
          d.amg.clear();
          d.matrix.clear();
          TrilinosWrappers::SparsityPattern sparsity(d.owned, d.communicator);
          for (unsigned int i = 0; i < n_local; ++i)
            {
              d.sorted_columns.assign(1, rows[i]);
              if (ids[i] != pinned_id)
                for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
                  d.sorted_columns.push_back(rows[candidates.source[nl.neighbour[k]]]);
              std::sort(d.sorted_columns.begin(), d.sorted_columns.end());
              d.sorted_columns.erase(std::unique(d.sorted_columns.begin(), d.sorted_columns.end()),
                                     d.sorted_columns.end());
              sparsity.add_entries(rows[i], d.sorted_columns.begin(), d.sorted_columns.end(), true);
            }
          sparsity.compress();
          d.matrix.reinit(sparsity);
          d.have_structure = true;
          ++d.n_structure_rebuilds;
          result.structure_rebuilt = true;
          d.amg_stale              = true; // the hierarchy refers to the replaced matrix
          const bool filled        = fill_values();
          AssertThrow(filled, ExcInternalError());
        }
      if (use_matrix)
        d.matrix_operator.reinit(d.matrix);

      if (d.parameters.matrix_free)
        {
          int pinned_local = -1;
          for (unsigned int i = 0; i < n_local; ++i)
            if (ids[i] == pinned_id)
              pinned_local = i;
          d.matrix_free_operator.reinit(nl, weights, candidates, rows, offset, pinned_local, d.rhs,
                                        d.parameters.single_precision_operator);
          if (!use_matrix)
            {
              // the mirrors' pressure offsets (none in a periodic box: skip the pair loop)
              const bool any_offset =
                std::any_of(candidates.pressure_offset.begin(), candidates.pressure_offset.end(),
                            [](const double offset) { return offset != 0; });
              for (unsigned int i = 0; i < n_local; ++i)
                {
                  double rhs_i = b[i];
                  if (any_offset)
                    for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
                      rhs_i -= d.matrix_free_operator.weight(k) * candidates.pressure_offset[nl.neighbour[k]];
                  d.rhs_values[i] = static_cast<int>(i) == pinned_local ? 0.0 : rhs_i;
                }
            }
        }

      // Without a Dirichlet part the system is singular with the constants as
      // null space: remove the mean of the right-hand side (after the mirror
      // terms), then either pin one particle or give the constant mode a
      // finite eigenvalue (the solve below).
      if (pin)
        {
          double sum = 0;
          for (unsigned int i = 0; i < n_local; ++i)
            if (ids[i] != pinned_id)
              sum += d.rhs_values[i];
          const unsigned int n_rows = fix_mean ? n_global : n_global - 1;
          const double       mean   = Utilities::MPI::sum(sum, d.communicator) / std::max(1u, n_rows);
          for (unsigned int i = 0; i < n_local; ++i)
            if (ids[i] != pinned_id)
              d.rhs_values[i] -= mean;
        }

      double *rhs_local      = d.rhs.begin();
      double *solution_local = d.solution.begin();
      for (unsigned int i = 0; i < n_local; ++i)
        {
          rhs_local[rows[i] - offset]      = d.rhs_values[i];
          solution_local[rows[i] - offset] = pressure[i];
        }
    }

    {
      TimerOutput::Scope scope(timer, "pressure solve");
      const double       b_norm = impl->rhs.l2_norm();
      if (impl->parameters.initial_guess == InitialGuess::zero)
        impl->solution = 0;
      if (b_norm == 0)
        {
          impl->solution = 0;
          result.iterations = 0;
          result.residual   = 0;
        }
      else
        {
          Implementation &                              d = *impl;
          // the point-Jacobi preconditioner without a matrix
          struct MatrixFreeJacobi
          {
            const MatrixFreeLaplacian &op;
            void
            vmult(TrilinosWrappers::MPI::Vector &dst, const TrilinosWrappers::MPI::Vector &src) const
            {
              op.apply_jacobi(dst, src);
            }
          } matrix_free_jacobi{d.matrix_free_operator};
          // 'mean': the constant mode, which A maps to zero, is given the
          // eigenvalue sigma (the mean diagonal entry, so that it is no
          // worse conditioned than the rest) by the rank-one term
          // sigma mean(x) 1. The system is then regular, and with V^T A = 0
          // its solution satisfies A x = b - (V^T b / V^T 1) 1: the right-hand
          // side made compatible with the left null vector V, whatever A's
          // symmetry.
          double sigma = 0;
          if (fix_mean)
            {
              double local = 0;
              if (d.parameters.matrix_free)
                local = d.matrix_free_operator.diagonal_sum();
              else
                for (unsigned int i = 0; i < n_local; ++i)
                  local += d.matrix.diag_element(rows[i]);
              sigma = Utilities::MPI::sum(local, d.communicator) / std::max(1u, n_global);
            }
          const auto apply = [&](TrilinosWrappers::MPI::Vector &dst, const TrilinosWrappers::MPI::Vector &src) {
            if (d.parameters.matrix_free)
              d.matrix_free_operator.vmult(dst, src);
            else
              d.matrix_operator.vmult(dst, src);
            if (fix_mean)
              dst.add(sigma * src.mean_value());
          };
          // the operator the Krylov solver sees: A, or ('mean') A + sigma 1 mean(.)
          struct SystemOperator
          {
            const decltype(apply) &apply_operator;
            void
            vmult(TrilinosWrappers::MPI::Vector &dst, const TrilinosWrappers::MPI::Vector &src) const
            {
              apply_operator(dst, src);
            }
          } system_operator{apply};
          // BiCGStab (or CG) checks its recursively updated residual
          // (deal.II's BiCGStab by default recomputes b - Ax in every
          // iteration, a third operator product); the true residual is
          // computed afterwards, and while it misses the tolerance the solve
          // continues from where it stopped (at most twice, within the
          // iteration limit).
          const double target = d.parameters.tolerance * b_norm;
          const auto   run    = [&](SolverControl &control) {
            const auto solve = [&](const auto &preconditioner) {
              if (d.parameters.method == KrylovMethod::cg)
                {
                  // symmetric operator (checked with the parameters)
                  SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
                  cg.solve(system_operator, d.solution, d.rhs, preconditioner);
                }
              else
                {
                  SolverBicgstab<TrilinosWrappers::MPI::Vector> bicgstab(
                    control, SolverBicgstab<TrilinosWrappers::MPI::Vector>::AdditionalData(false));
                  bicgstab.solve(system_operator, d.solution, d.rhs, preconditioner);
                }
            };
            if (d.parameters.preconditioner == Preconditioner::amg)
              {
                TrilinosWrappers::PreconditionAMG::AdditionalData data;
                data.elliptic              = true;
                data.higher_order_elements = false;
                data.smoother_sweeps       = 2;
                data.aggregation_threshold = 0.02;
                // The hierarchy is kept while the matrix structure is
                // unchanged (the values change a little from step to step):
                // it is rebuilt when the structure changes or when the
                // iteration count has doubled (and grown by 10) since the last build.
                const bool rebuild = d.amg_stale;
                if (rebuild)
                  {
                    d.amg.initialize(d.matrix, data);
                    d.amg_stale = false;
                  }
                solve(d.amg);
                if (rebuild)
                  d.amg_fresh_iterations = control.last_step();
                else if (control.last_step() > std::max(2 * d.amg_fresh_iterations, d.amg_fresh_iterations + 10))
                  d.amg_stale = true;
              }
            else if (d.parameters.matrix_free && d.parameters.method == KrylovMethod::cg)
              {
                // fused vector operations (jacobi_cg.h); the same iteration as SolverCG
                const JacobiCgResult cg = d.jacobi_cg.solve(d.matrix_free_operator, fix_mean ? sigma : 0.0, n_global,
                                                            d.solution, d.rhs, target, control.max_steps(),
                                                            d.communicator);
                if (control.check(cg.iterations, cg.residual) != SolverControl::success)
                  throw SolverControl::NoConvergence(cg.iterations, cg.residual);
              }
            else if (d.parameters.matrix_free)
              solve(matrix_free_jacobi);
            else
              {
                d.jacobi.initialize(d.matrix);
                solve(d.jacobi);
              }
          };
          result.iterations = 0;
          for (unsigned int attempt = 0;; ++attempt)
            {
              SolverControl control(d.parameters.maximum_iterations - result.iterations, target, false, false);
              bool          stopped = false;
              try
                {
                  run(control);
                }
              catch (const SolverControl::NoConvergence &)
                {
                  stopped     = true;
                  d.amg_stale = true;
                }
              result.iterations += control.last_step();
              apply(d.residual, d.solution);
              d.residual -= d.rhs;
              const double true_residual = d.residual.l2_norm();
              result.residual            = true_residual / b_norm;
              if (true_residual <= target * 1.01)
                break;
              if (stopped || attempt == 2 || result.iterations >= d.parameters.maximum_iterations)
                {
                  result.converged = false;
                  break;
                }
            }
        }
      const double *solution_local = impl->solution.begin();
      double        gauge          = 0;
      if (fix_mean)
        {
          for (unsigned int i = 0; i < n_local; ++i)
            if (ids[i] == gauge_id)
              gauge = solution_local[rows[i] - offset];
          gauge = Utilities::MPI::sum(gauge, impl->communicator);
        }
      for (unsigned int i = 0; i < n_local; ++i)
        pressure[i] = solution_local[rows[i] - offset] - gauge;
    }
    return result;
  }
} // namespace veisph
