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

#include <algorithm>
#include <limits>

namespace veisph
{
  using namespace dealii;

  struct PressureSolver::Implementation
  {
    MPI_Comm                         communicator;
    Parameters::PressureSolver       parameters;
    TrilinosWrappers::SparseMatrix   matrix;
    TrilinosWrappers::MPI::Vector    solution, rhs, residual;
    TrilinosWrappers::PreconditionJacobi jacobi;
    TrilinosWrappers::PreconditionAMG    amg;
    /** Whether the AMG hierarchy must be rebuilt before the next solve. */
    bool                                 amg_stale = true;
    /** Iterations of the first solve after the last AMG build. */
    unsigned int                         amg_fresh_iterations = 0;
    std::vector<std::pair<types::global_dof_index, double>> row_entries;
    std::vector<types::global_dof_index> flat_columns, previous_columns;
    std::vector<double>                  flat_values, rhs_values;
    std::vector<std::size_t>             row_start, previous_row_start;
    unsigned int                         previous_offset = 0, previous_n_global = 0;
    unsigned int                         n_structure_rebuilds = 0;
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
      // rows merged into flat (column, value) arrays: neighbours that share a
      // source particle (mirrors, periodic images) add into one column
      auto &cols = impl->flat_columns;
      auto &vals = impl->flat_values;
      auto &row_start = impl->row_start;
      cols.clear();
      vals.clear();
      row_start.assign(n_local + 1, 0);
      impl->rhs_values.resize(n_local);
      for (unsigned int i = 0; i < n_local; ++i)
        {
          auto &entries = impl->row_entries;
          double rhs_i   = b[i];
          double diag    = 0;
          entries.clear();
          for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
            {
              const unsigned int c = nl.neighbour[k];
              const double       L = weights[k];
              diag -= L;
              entries.emplace_back(rows[candidates.source[c]], L);
              rhs_i -= L * candidates.pressure_offset[c];
            }
          entries.emplace_back(rows[i], diag);
          std::sort(entries.begin(), entries.end(),
                    [](const auto &a, const auto &c) { return a.first < c.first; });
          unsigned int m = 0;
          for (unsigned int e = 0; e < entries.size(); ++e)
            if (m > 0 && entries[m - 1].first == entries[e].first)
              entries[m - 1].second += entries[e].second;
            else
              entries[m++] = entries[e];
          entries.resize(m);
          if (ids[i] == pinned_id)
            {
              double d = 0;
              for (const auto &e : entries)
                if (e.first == rows[i])
                  d = e.second;
              if (d == 0)
                d = 1;
              entries.assign(1, {rows[i], d});
              rhs_i = 0;
            }
          impl->rhs_values[i] = rhs_i;
          for (const auto &e : entries)
            {
              cols.push_back(e.first);
              vals.push_back(e.second);
            }
          row_start[i + 1] = cols.size();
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
              sum += impl->rhs_values[i];
          const double mean = Utilities::MPI::sum(sum, impl->communicator) / std::max(1u, n_global - 1);
          for (unsigned int i = 0; i < n_local; ++i)
            if (ids[i] != pinned_id)
              impl->rhs_values[i] -= mean;
        }

      // rebuild the Trilinos structure only when some row's columns changed
      int changed = (cols != impl->previous_columns || row_start != impl->previous_row_start ||
                     offset != impl->previous_offset || n_global != impl->previous_n_global) ? 1 : 0;
      changed     = Utilities::MPI::max(changed, impl->communicator);
      if (changed)
        {
          IndexSet owned(n_global);
          owned.add_range(offset, offset + n_local);
          owned.compress();
          TrilinosWrappers::SparsityPattern sparsity(owned, impl->communicator);
          for (unsigned int i = 0; i < n_local; ++i)
            sparsity.add_entries(rows[i], cols.begin() + row_start[i], cols.begin() + row_start[i + 1], true);
          sparsity.compress();
          impl->matrix.reinit(sparsity);
          impl->rhs.reinit(owned, impl->communicator);
          impl->solution.reinit(owned, impl->communicator);
          impl->residual.reinit(owned, impl->communicator);
          impl->previous_columns   = cols;
          impl->previous_row_start = row_start;
          impl->previous_offset    = offset;
          impl->previous_n_global  = n_global;
          ++impl->n_structure_rebuilds;
          result.structure_rebuilt = true;
          impl->amg_stale = true; // the hierarchy refers to the replaced matrix
        }
      for (unsigned int i = 0; i < n_local; ++i)
        {
          impl->matrix.set(rows[i], row_start[i + 1] - row_start[i], cols.data() + row_start[i],
                           vals.data() + row_start[i], false);
          impl->rhs[rows[i]]      = impl->rhs_values[i];
          impl->solution[rows[i]] = pressure[i];
        }
      impl->matrix.compress(VectorOperation::insert);
      impl->rhs.compress(VectorOperation::insert);
      impl->solution.compress(VectorOperation::insert);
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
                  bicgstab.solve(impl->matrix, impl->solution, impl->rhs, impl->amg);
                  if (rebuild)
                    impl->amg_fresh_iterations = control.last_step();
                  else if (control.last_step() > std::max(2 * impl->amg_fresh_iterations, impl->amg_fresh_iterations + 10))
                    impl->amg_stale = true;
                }
              else
                {
                  impl->jacobi.initialize(impl->matrix);
                  bicgstab.solve(impl->matrix, impl->solution, impl->rhs, impl->jacobi);
                }
            }
          catch (const SolverControl::NoConvergence &)
            {
              result.converged = false;
              impl->amg_stale  = true;
            }
          result.iterations = control.last_step();
          impl->matrix.vmult(impl->residual, impl->solution);
          impl->residual -= impl->rhs;
          result.residual = impl->residual.l2_norm() / b_norm;
          if (result.residual > impl->parameters.tolerance * 1.01)
            result.converged = false;
        }
      for (unsigned int i = 0; i < n_local; ++i)
        pressure[i] = impl->solution[rows[i]];
    }
    return result;
  }
} // namespace veisph
