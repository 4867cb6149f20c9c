// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/index_set.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <deal.II/lac/solver_bicgstab.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>

#include <veisph/pressure/viscous_solver.h>

#include <Epetra_CrsMatrix.h>
#include <Epetra_Map.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace veisph
{
  using namespace dealii;

  struct ViscousSolver::Implementation
  {
    /** The rows of this step: per owned particle its block columns (global particle rows) and 2x2 blocks. */
    void
    assemble_rows(const NeighbourList &nl, const CandidateSet &candidates, const std::vector<unsigned int> &rows,
                  const double coefficient, const std::vector<Vector2> &rhs, const unsigned int offset);

    /** Vectors (and a new structure) for the partition [offset, offset + n_local) of n_global particles. */
    void
    update_partition(const unsigned int n_local, const unsigned int offset, const unsigned int n_global);

    /** Write the rows into the matrix, rebuilding its structure if a row lacks a column. Collective. */
    bool
    fill_matrix(const unsigned int offset, const std::vector<unsigned int> &rows);

    /** Write the rows' values into the current structure; false if an entry is missing (or, for AMG, extra). */
    bool
    write_values(const std::vector<unsigned int> &rows);

    /** The Krylov solve with restarts while the true residual misses the tolerance. Collective. */
    void
    solve_system(const double b_norm, Result &result);

    /** One Krylov solve with the chosen method and @p preconditioner. */
    template <typename PreconditionerType>
    void
    run_krylov(SolverControl &control, const PreconditionerType &preconditioner);

    MPI_Comm                comm;
    ViscousSolverParameters parameters;

    IndexSet                             owned;
    TrilinosWrappers::SparseMatrix       matrix;
    TrilinosWrappers::MPI::Vector        solution, rhs, residual;
    TrilinosWrappers::PreconditionJacobi jacobi;
    TrilinosWrappers::PreconditionAMG    amg;
    bool                                 have_vectors = false, have_structure = false;
    unsigned int                         previous_offset = 0, previous_n_global = 0;
    /** Per row of assemble_rows(): its blocks [block_start[q], block_start[q+1]), their source real particles. */
    std::vector<std::size_t>  block_start;
    std::vector<unsigned int> block_source;
    /** Whether a block has off-diagonal entries (else the structure holds only its diagonal). */
    std::vector<bool>                    block_coupled;
    std::vector<int>                     column_of_real, position_of_column;
    std::vector<Matrix2>                 block;
    std::vector<Vector2>                 rhs_values;
    std::vector<int>                     slot_of_real;
    std::vector<unsigned int>            row_sources, order, particle_of_row;
    std::vector<Matrix2>                 row_blocks;
    std::vector<types::global_dof_index> columns;
  };



  ViscousSolver::ViscousSolver(const MPI_Comm comm, const ViscousSolverParameters &parameters)
    : impl(std::make_unique<Implementation>())
  {
    impl->comm       = comm;
    impl->parameters = parameters;
  }



  ViscousSolver::~ViscousSolver() = default;



  ViscousSolver::Result
  ViscousSolver::solve(const NeighbourList &nl, const CandidateSet &candidates, const std::vector<unsigned int> &rows,
                       const double coefficient, const std::vector<Vector2> &rhs, std::vector<Vector2> &velocity,
                       TimerOutput &timer)
  {
    Implementation    &d        = *impl;
    const unsigned int n_local  = nl.n_particles();
    const unsigned int n_global = Utilities::MPI::sum(n_local, d.comm);
    unsigned int       offset   = std::numeric_limits<unsigned int>::max();
    for (unsigned int i = 0; i < n_local; ++i)
      offset = std::min(offset, rows[i]);
    if (n_local == 0)
      offset = 0;
    Result result;
    {
      TimerOutput::Scope scope(timer, "viscous assembly");
      d.update_partition(n_local, offset, n_global);
      d.assemble_rows(nl, candidates, rows, coefficient, rhs, offset);
      result.structure_rebuilt = d.fill_matrix(offset, rows);
      double *b                = d.rhs.begin();
      double *x                = d.solution.begin();
      for (unsigned int i = 0; i < n_local; ++i)
        for (unsigned int a = 0; a < dim; ++a)
          {
            b[2 * (rows[i] - offset) + a] = d.rhs_values[rows[i] - offset][a];
            x[2 * (rows[i] - offset) + a] = velocity[i][a];
          }
    }
    {
      TimerOutput::Scope scope(timer, "viscous solve");
      const double       b_norm = d.rhs.l2_norm();
      if (b_norm == 0)
        d.solution = 0;
      else
        d.solve_system(b_norm, result);
      const double *x = d.solution.begin();
      for (unsigned int i = 0; i < n_local; ++i)
        velocity[i] = Vector2({x[2 * (rows[i] - offset)], x[2 * (rows[i] - offset) + 1]});
    }
    return result;
  }



  void
  ViscousSolver::Implementation::update_partition(const unsigned int n_local, const unsigned int offset,
                                                  const unsigned int n_global)
  {
    // decided together: the reinit below is collective
    const int changed =
      Utilities::MPI::max((!have_vectors || offset != previous_offset || n_global != previous_n_global) ? 1 : 0, comm);
    if (!changed)
      return;
    owned = IndexSet(std::size_t(2) * n_global);
    owned.add_range(std::size_t(2) * offset, std::size_t(2) * (offset + n_local));
    owned.compress();
    rhs.reinit(owned, comm);
    solution.reinit(owned, comm);
    residual.reinit(owned, comm);
    have_vectors      = true;
    have_structure    = false;
    previous_offset   = offset;
    previous_n_global = n_global;
  }



  void
  ViscousSolver::Implementation::assemble_rows(const NeighbourList &nl, const CandidateSet &candidates,
                                               const std::vector<unsigned int> &rows, const double coefficient,
                                               const std::vector<Vector2> &r, const unsigned int offset)
  {
    const unsigned int n_local = nl.n_particles();
    slot_of_real.assign(rows.size(), -1);
    block_start.assign(1, 0);
    block_source.clear();
    block_coupled.clear();
    block.clear();
    rhs_values.resize(n_local);
    // rows in their global order, so that the structure does not depend on
    // the particles' order on the rank
    particle_of_row.resize(n_local);
    for (unsigned int i = 0; i < n_local; ++i)
      particle_of_row[rows[i] - offset] = i;
    for (unsigned int q = 0; q < n_local; ++q)
      {
        const unsigned int i = particle_of_row[q];
        // the particle itself first, then each source in the order met
        row_sources.assign(1, i);
        row_blocks.assign(1, Matrix2());
        slot_of_real[i] = 0;
        Vector2 b       = r[i];
        double  sum_L   = 0;
        for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
          {
            const unsigned int c = nl.neighbour[k];
            const unsigned int s = candidates.source[c];
            const double       L = coefficient * nl.L[k];
            sum_L += L;
            int &slot = slot_of_real[s];
            if (slot < 0)
              {
                slot = row_sources.size();
                row_sources.push_back(s);
                row_blocks.emplace_back();
              }
            const Matrix2 &M = candidates.velocity_map[c];
            for (unsigned int a = 0; a < dim; ++a)
              for (unsigned int e = 0; e < dim; ++e)
                row_blocks[slot][a][e] -= L * M[a][e];
            b += L * candidates.velocity_offset[c];
          }
        for (unsigned int a = 0; a < dim; ++a)
          row_blocks[0][a][a] += 1 + sum_L;
        rhs_values[q] = b;
        // the blocks in the order of their global columns (the sparsity's order)
        order.resize(row_sources.size());
        std::iota(order.begin(), order.end(), 0u);
        std::sort(order.begin(), order.end(), [&](const unsigned int p, const unsigned int q) {
          return rows[row_sources[p]] < rows[row_sources[q]];
        });
        for (const unsigned int p : order)
          {
            block_source.push_back(row_sources[p]);
            block.push_back(row_blocks[p]);
            // (the two components couple only through mirrors whose map is not diagonal)
            block_coupled.push_back(row_blocks[p][0][1] != 0 || row_blocks[p][1][0] != 0);
          }
        block_start.push_back(block_source.size());
        for (const unsigned int s : row_sources)
          slot_of_real[s] = -1;
      }
  }



  bool
  ViscousSolver::Implementation::fill_matrix(const unsigned int offset, const std::vector<unsigned int> &rows)
  {
    // The structure is kept while every row finds its columns in it (with
    // Jacobi it may hold more: a stored zero changes neither the products
    // nor the diagonal; AMG's aggregation sees the graph, so it gets the
    // rows' own columns), as PpeMatrix keeps the PPE's. Decided together:
    // the rebuild is collective.
    int changed = (!have_structure || !write_values(rows)) ? 1 : 0;
    changed     = Utilities::MPI::max(changed, comm);
    if (!changed)
      return false;
    amg.clear();
    jacobi.clear();
    matrix.clear();
    TrilinosWrappers::SparsityPattern sparsity(owned, comm);
    const unsigned int                n_local = block_start.size() - 1;
    for (unsigned int q = 0; q < n_local; ++q)
      for (unsigned int a = 0; a < dim; ++a)
        {
          columns.clear();
          for (std::size_t p = block_start[q]; p < block_start[q + 1]; ++p)
            for (unsigned int e = 0; e < dim; ++e)
              if (e == a || block_coupled[p])
                columns.push_back(2 * types::global_dof_index(rows[block_source[p]]) + e);
          sparsity.add_entries(2 * types::global_dof_index(offset + q) + a, columns.begin(), columns.end(), true);
        }
    sparsity.compress();
    matrix.reinit(sparsity);
    have_structure     = true;
    const bool written = write_values(rows);
    AssertThrow(written, ExcInternalError());
    return true;
  }



  bool
  ViscousSolver::Implementation::write_values(const std::vector<unsigned int> &rows)
  {
    const Epetra_CrsMatrix &A = matrix.trilinos_matrix();
    int                    *ptr;
    int                    *ind;
    double                 *val;
    A.ExtractCrsDataPointers(ptr, ind, val);
    const Epetra_Map &col_map = A.ColMap();
    const Epetra_Map &row_map = A.RowMap();
    // the matrix's local column of each component of every real particle (-1: none)
    column_of_real.resize(2 * rows.size());
    for (std::size_t c = 0; c < rows.size(); ++c)
      for (unsigned int e = 0; e < dim; ++e)
        column_of_real[2 * c + e] = col_map.LID(static_cast<int>(2 * rows[c] + e));
    position_of_column.assign(col_map.NumMyElements(), -1);
    std::fill(val, val + ptr[A.NumMyRows()], 0.0);
    const bool         exact   = parameters.preconditioner == Preconditioner::amg;
    const unsigned int n_local = block_start.size() - 1;
    const int          first   = row_map.MinMyGID();
    for (unsigned int q = 0; q < n_local; ++q)
      for (unsigned int a = 0; a < dim; ++a)
        {
          const int row = row_map.LID(first + static_cast<int>(2 * q + a));
          for (int e = ptr[row]; e < ptr[row + 1]; ++e)
            position_of_column[ind[e]] = e;
          int  n_used = 0;
          bool found  = true;
          for (std::size_t p = block_start[q]; p < block_start[q + 1] && found; ++p)
            for (unsigned int e = 0; e < dim; ++e)
              {
                if (e != a && !block_coupled[p])
                  continue;
                const int col = column_of_real[2 * block_source[p] + e];
                const int pos = col < 0 ? -1 : position_of_column[col];
                if (pos < 0)
                  {
                    found = false;
                    break;
                  }
                val[pos] = block[p][a][e];
                ++n_used;
              }
          for (int e = ptr[row]; e < ptr[row + 1]; ++e)
            position_of_column[ind[e]] = -1;
          if (!found || (exact && n_used != ptr[row + 1] - ptr[row]))
            return false;
        }
    return true;
  }



  void
  ViscousSolver::Implementation::solve_system(const double b_norm, Result &result)
  {
    const bool with_amg = parameters.preconditioner == Preconditioner::amg;
    if (with_amg)
      {
        // one constant mode per velocity component (the unknowns are interleaved)
        TrilinosWrappers::PreconditionAMG::AdditionalData data;
        data.elliptic              = true;
        data.higher_order_elements = false;
        data.smoother_sweeps       = 2;
        data.aggregation_threshold = 0.02;
        const unsigned int n_owned = owned.n_elements();
        data.constant_modes.assign(dim, std::vector<bool>(n_owned, false));
        for (unsigned int k = 0; k < n_owned; ++k)
          data.constant_modes[k % dim][k] = true;
        amg.initialize(matrix, data);
      }
    else
      jacobi.initialize(matrix);
    // the Krylov solver checks its own residual; the true residual is
    // computed afterwards, and while it misses the tolerance the solve
    // continues from where it stopped (at most twice, within the limit)
    const double target = parameters.tolerance * b_norm;
    result.iterations   = 0;
    for (unsigned int attempt = 0;; ++attempt)
      {
        SolverControl control(parameters.maximum_iterations - result.iterations, target, false, false);
        bool          stopped = false;
        try
          {
            if (with_amg)
              run_krylov(control, amg);
            else
              run_krylov(control, jacobi);
          }
        catch (const SolverControl::NoConvergence &)
          {
            stopped = true;
          }
        result.iterations += control.last_step();
        const double true_residual = matrix.residual(residual, solution, rhs);
        result.residual            = true_residual / b_norm;
        if (true_residual <= target * 1.01)
          break;
        if (stopped || attempt == 2 || result.iterations >= parameters.maximum_iterations ||
            !std::isfinite(true_residual))
          {
            result.converged = false;
            break;
          }
      }
  }



  template <typename PreconditionerType>
  void
  ViscousSolver::Implementation::run_krylov(SolverControl &control, const PreconditionerType &preconditioner)
  {
    using Vector = TrilinosWrappers::MPI::Vector;
    switch (parameters.method)
      {
        case ViscousKrylovMethod::cg:
          {
            SolverCG<Vector> cg(control);
            cg.solve(matrix, solution, rhs, preconditioner);
            break;
          }
        case ViscousKrylovMethod::bicgstab:
          {
            SolverBicgstab<Vector> bicgstab(control, SolverBicgstab<Vector>::AdditionalData(false));
            bicgstab.solve(matrix, solution, rhs, preconditioner);
            break;
          }
        case ViscousKrylovMethod::gmres:
          {
            // right preconditioning: the solver's residual is the true one
            SolverGMRES<Vector> gmres(control, SolverGMRES<Vector>::AdditionalData(32, true));
            gmres.solve(matrix, solution, rhs, preconditioner);
            break;
          }
      }
  }
} // namespace veisph
