// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/index_set.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <deal.II/lac/solver_bicgstab.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>

#include <veisph/pressure_solver.h>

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
     * Epetra_CrsMatrix::Multiply(); four rows are summed at a time so that
     * the four sums form independent dependency chains (Epetra's single
     * running sum is latency bound). Off-rank columns are imported into a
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
        double *           y = dst.begin();
        const int *        p = row_pointer;
        const int *        c = column;
        const double *     v = value;
        int                i = 0;
        for (; i + 4 <= n_rows; i += 4)
          {
            const int b0 = p[i], b1 = p[i + 1], b2 = p[i + 2], b3 = p[i + 3], e3 = p[i + 4];
            const int n  = std::min(std::min(b1 - b0, b2 - b1), std::min(b3 - b2, e3 - b3));
            double    s0 = 0, s1 = 0, s2 = 0, s3 = 0;
            for (int k = 0; k < n; ++k)
              {
                s0 += v[b0 + k] * x[c[b0 + k]];
                s1 += v[b1 + k] * x[c[b1 + k]];
                s2 += v[b2 + k] * x[c[b2 + k]];
                s3 += v[b3 + k] * x[c[b3 + k]];
              }
            for (int k = b0 + n; k < b1; ++k)
              s0 += v[k] * x[c[k]];
            for (int k = b1 + n; k < b2; ++k)
              s1 += v[k] * x[c[k]];
            for (int k = b2 + n; k < b3; ++k)
              s2 += v[k] * x[c[k]];
            for (int k = b3 + n; k < e3; ++k)
              s3 += v[k] * x[c[k]];
            y[i]     = s0;
            y[i + 1] = s1;
            y[i + 2] = s2;
            y[i + 3] = s3;
          }
        for (; i < n_rows; ++i)
          {
            double s = 0;
            for (int k = p[i]; k < p[i + 1]; ++k)
              s += v[k] * x[c[k]];
            y[i] = s;
          }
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
    Parameters::PressureSolver       parameters;
    TrilinosWrappers::SparseMatrix   matrix;
    InterleavedRowOperator           matrix_operator;
    TrilinosWrappers::MPI::Vector    solution, rhs, residual;
    TrilinosWrappers::PreconditionJacobi jacobi;
    TrilinosWrappers::PreconditionAMG    amg;
    /** Whether the AMG hierarchy must be rebuilt before the next solve. */
    bool                                 amg_stale = true;
    /** Iterations of the first solve after the last AMG build. */
    unsigned int                         amg_fresh_iterations = 0;
    /** Whether a matrix exists for the current row partition. */
    bool                                 have_structure = false;
    unsigned int                         previous_offset = 0, previous_n_global = 0;
    unsigned int                         n_structure_rebuilds = 0;

    // Assembly scratch, kept between steps. Each row is a list of distinct
    // source real particles (the particle itself first) with merged values.
    /** Slot of a real particle in the row being assembled (-1: none). */
    std::vector<int>          slot_of_real;
    /** Source real particle and value of every merged entry, rows one after another. */
    std::vector<unsigned int> entry_source;
    std::vector<double>       entry_value;
    std::vector<std::size_t>  entry_start;
    std::vector<double>       rhs_values;
    /** Epetra local column of every real particle in the current matrix (-1: none). */
    std::vector<int>          column_of_real;
    /** Position in the current Epetra row of a local column (-1: not in the row). */
    std::vector<int>          position_of_column;
    /** Position in Epetra's value array of every merged entry. */
    std::vector<int>          entry_position;
    std::vector<types::global_dof_index> sorted_columns;
  };



  PressureSolver::PressureSolver(const MPI_Comm comm, const Parameters::PressureSolver &parameters)
    : impl(std::make_unique<Implementation>())
  {
    impl->communicator = comm;
    impl->parameters   = parameters;
  }



  PressureSolver::~PressureSolver() = default;



  PressureSolver::Result
  PressureSolver::solve(const NeighbourList &nl, const std::vector<double> &weights, const CandidateSet &candidates, const std::vector<unsigned int> &rows,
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

    // the pinned particle: the smallest global id
    unsigned int local_min = std::numeric_limits<unsigned int>::max();
    for (unsigned int i = 0; i < n_local; ++i)
      local_min = std::min(local_min, ids[i]);
    const unsigned int pinned_id = pin ? Utilities::MPI::min(local_min, impl->communicator) :
                                         std::numeric_limits<unsigned int>::max();

    {
      TimerOutput::Scope scope(timer, "pressure assembly");
      Implementation &   d      = *impl;
      const unsigned int n_real = rows.size();

      // Rows as lists of distinct source particles with merged values:
      // neighbours that share a source particle (mirrors, periodic images)
      // add into one entry. A per-real-particle slot marker replaces a sort.
      d.slot_of_real.resize(n_real, -1);
      d.entry_source.clear();
      d.entry_value.clear();
      // a row has at most one entry per pair plus the diagonal: reserve that
      // bound once instead of letting push_back double the capacity
      d.entry_source.reserve(nl.n_pairs() + n_local);
      d.entry_value.reserve(nl.n_pairs() + n_local);
      d.entry_start.assign(n_local + 1, 0);
      d.rhs_values.resize(n_local);
      for (unsigned int i = 0; i < n_local; ++i)
        {
          const std::size_t base  = d.entry_source.size();
          double            rhs_i = b[i];
          double            diag  = 0;
          d.slot_of_real[i]       = 0;
          d.entry_source.push_back(i);
          d.entry_value.push_back(0);
          for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
            {
              const unsigned int c = nl.neighbour[k];
              const unsigned int s = candidates.source[c];
              const double       L = weights[k];
              diag -= L;
              int &slot = d.slot_of_real[s];
              if (slot < 0)
                {
                  slot = d.entry_source.size() - base;
                  d.entry_source.push_back(s);
                  d.entry_value.push_back(L);
                }
              else
                d.entry_value[base + slot] += L;
              rhs_i -= L * candidates.pressure_offset[c];
            }
          // the diagonal: -sum L plus the particle's own mirrors and images
          d.entry_value[base] += diag;
          for (std::size_t e = base; e < d.entry_source.size(); ++e)
            d.slot_of_real[d.entry_source[e]] = -1;
          if (ids[i] == pinned_id)
            {
              if (d.entry_value[base] == 0)
                d.entry_value[base] = 1;
              d.entry_source.resize(base + 1);
              d.entry_value.resize(base + 1);
              rhs_i = 0;
            }
          d.rhs_values[i]      = rhs_i;
          d.entry_start[i + 1] = d.entry_source.size();
        }

      // Without a Dirichlet part the system is singular with the constants as
      // null space: remove the mean of the right-hand side (after the mirror
      // terms) so that it is compatible (exactly for a symmetric matrix, to
      // truncation error otherwise), then pin one particle.
      if (pin)
        {
          double sum = 0;
          for (unsigned int i = 0; i < n_local; ++i)
            if (ids[i] != pinned_id)
              sum += d.rhs_values[i];
          const double mean = Utilities::MPI::sum(sum, d.communicator) / std::max(1u, n_global - 1);
          for (unsigned int i = 0; i < n_local; ++i)
            if (ids[i] != pinned_id)
              d.rhs_values[i] -= mean;
        }

      // Find every merged entry in the existing Epetra matrix. The structure
      // is kept when each entry is there; with Jacobi it may also hold stale
      // columns (set to zero: a stored zero changes neither the products,
      // which Epetra and the operator above sum in storage order, nor the
      // diagonal). AMG gets the exact structure (its aggregation sees the
      // graph).
      const bool superset_allowed = d.parameters.preconditioner != "amg";
      const auto locate_entries   = [&]() -> bool {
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
        d.entry_position.resize(d.entry_source.size());
        bool found = true;
        for (unsigned int i = 0; i < n_local && found; ++i)
          {
            const int r = rows[i] - offset;
            for (int e = ptr[r]; e < ptr[r + 1]; ++e)
              d.position_of_column[ind[e]] = e;
            const std::size_t n_entries = d.entry_start[i + 1] - d.entry_start[i];
            if (n_entries > static_cast<std::size_t>(ptr[r + 1] - ptr[r]) ||
                (!superset_allowed && n_entries != static_cast<std::size_t>(ptr[r + 1] - ptr[r])))
              found = false;
            for (std::size_t e = d.entry_start[i]; e < d.entry_start[i + 1] && found; ++e)
              {
                const int col = d.column_of_real[d.entry_source[e]];
                const int pos = col < 0 ? -1 : d.position_of_column[col];
                if (pos < 0)
                  found = false;
                d.entry_position[e] = pos;
              }
            for (int e = ptr[r]; e < ptr[r + 1]; ++e)
              d.position_of_column[ind[e]] = -1;
          }
        return found;
      };

      int changed = (!d.have_structure || offset != d.previous_offset || n_global != d.previous_n_global) ? 1 : 0;
      if (!changed)
        changed = locate_entries() ? 0 : 1;
      changed = Utilities::MPI::max(changed, d.communicator);
      if (changed)
        {
          // release the old matrix (and the AMG hierarchy that refers to
          // it) first, so that the old and the new one never coexist
          d.amg.clear();
          d.matrix.clear();
          IndexSet owned(n_global);
          owned.add_range(offset, offset + n_local);
          owned.compress();
          TrilinosWrappers::SparsityPattern sparsity(owned, d.communicator);
          for (unsigned int i = 0; i < n_local; ++i)
            {
              d.sorted_columns.clear();
              for (std::size_t e = d.entry_start[i]; e < d.entry_start[i + 1]; ++e)
                d.sorted_columns.push_back(rows[d.entry_source[e]]);
              std::sort(d.sorted_columns.begin(), d.sorted_columns.end());
              sparsity.add_entries(rows[i], d.sorted_columns.begin(), d.sorted_columns.end(), true);
            }
          sparsity.compress();
          d.matrix.reinit(sparsity);
          d.matrix_operator.reinit(d.matrix);
          d.rhs.reinit(owned, d.communicator);
          d.solution.reinit(owned, d.communicator);
          d.residual.reinit(owned, d.communicator);
          d.have_structure    = true;
          d.previous_offset   = offset;
          d.previous_n_global = n_global;
          ++d.n_structure_rebuilds;
          result.structure_rebuilt = true;
          d.amg_stale              = true; // the hierarchy refers to the replaced matrix
          const bool found         = locate_entries();
          AssertThrow(found, ExcInternalError());
        }
      else
        d.matrix_operator.reinit(d.matrix);

      // write the values straight into Epetra's storage, and the vectors
      // through their local arrays
      {
        int *    ptr;
        int *    ind;
        double * val;
        d.matrix.trilinos_matrix().ExtractCrsDataPointers(ptr, ind, val);
        std::fill(val, val + ptr[n_local], 0.0);
        for (std::size_t e = 0; e < d.entry_source.size(); ++e)
          val[d.entry_position[e]] = d.entry_value[e];
        double *rhs_local      = d.rhs.begin();
        double *solution_local = d.solution.begin();
        for (unsigned int i = 0; i < n_local; ++i)
          {
            rhs_local[rows[i] - offset]      = d.rhs_values[i];
            solution_local[rows[i] - offset] = pressure[i];
          }
      }
    }

    {
      TimerOutput::Scope scope(timer, "pressure solve");
      const double       b_norm = impl->rhs.l2_norm();
      if (impl->parameters.initial_guess == "zero")
        impl->solution = 0;
      if (b_norm == 0)
        {
          impl->solution = 0;
          result.iterations = 0;
          result.residual   = 0;
        }
      else
        {
          SolverControl control(impl->parameters.maximum_iterations, impl->parameters.tolerance * b_norm, false,
                                false);
          SolverBicgstab<TrilinosWrappers::MPI::Vector> bicgstab(control);
          try
            {
              if (impl->parameters.preconditioner == "amg")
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
                  const bool rebuild = impl->amg_stale;
                  if (rebuild)
                    {
                      impl->amg.initialize(impl->matrix, data);
                      impl->amg_stale = false;
                    }
                  bicgstab.solve(impl->matrix_operator, impl->solution, impl->rhs, impl->amg);
                  if (rebuild)
                    impl->amg_fresh_iterations = control.last_step();
                  else if (control.last_step() > std::max(2 * impl->amg_fresh_iterations, impl->amg_fresh_iterations + 10))
                    impl->amg_stale = true;
                }
              else
                {
                  impl->jacobi.initialize(impl->matrix);
                  bicgstab.solve(impl->matrix_operator, impl->solution, impl->rhs, impl->jacobi);
                }
            }
          catch (const SolverControl::NoConvergence &)
            {
              result.converged = false;
              impl->amg_stale  = true;
            }
          result.iterations = control.last_step();
          impl->matrix_operator.vmult(impl->residual, impl->solution);
          impl->residual -= impl->rhs;
          result.residual = impl->residual.l2_norm() / b_norm;
          if (result.residual > impl->parameters.tolerance * 1.01)
            result.converged = false;
        }
      const double *solution_local = impl->solution.begin();
      for (unsigned int i = 0; i < n_local; ++i)
        pressure[i] = solution_local[rows[i] - offset];
    }
    return result;
  }
} // namespace veisph
