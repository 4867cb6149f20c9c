// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/index_set.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <deal.II/lac/solver_bicgstab.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_vector.h>

#include <veisph/pressure/jacobi_cg.h>
#include <veisph/pressure/matrix_free_laplacian.h>
#include <veisph/pressure/ppe_matrix.h>
#include <veisph/pressure/pressure_solver.h>

#include <algorithm>
#include <limits>

namespace veisph
{
  using namespace dealii;

  struct PressureSolver::Implementation
  {
    /** The vectors (and any matrix) for the row partition [offset, offset + n_local) of n_global rows. Collective. */
    void
    update_partition(const unsigned int n_local, const unsigned int offset, const unsigned int n_global);

    /** The assembled matrix of this step, its structure rebuilt if needed. Collective. */
    void
    assemble_matrix(const PpeMatrix::Rows &r, Result &result);

    /** The matrix-free operator of this step and, without a matrix, the right-hand side with the mirror terms. */
    void
    assemble_matrix_free(const PpeMatrix::Rows &r, const bool use_matrix);

    /** Make the right-hand side mean-free (the constants are the null space). Collective. */
    void
    remove_rhs_mean(const std::vector<unsigned int> &ids, const unsigned int pinned_id, const unsigned int n_global);

    /** A x, or ('mean') A x + sigma mean(x) 1. */
    void
    apply(TrilinosWrappers::MPI::Vector &dst, const TrilinosWrappers::MPI::Vector &src) const;

    /** The Krylov solve with restarts while the true residual misses the tolerance. Collective. */
    void
    solve_system(const double b_norm, const unsigned int n_local, const unsigned int n_global,
                 const std::vector<unsigned int> &rows, Result &result);

    /** One Krylov solve with @p control, with the chosen method and preconditioner. Collective. */
    void
    run_krylov(SolverControl &control, const double target, const unsigned int n_global);

    MPI_Comm                 communicator;
    PressureSolverParameters parameters;
    PpeMatrix                matrix;
    MatrixFreeLaplacian      matrix_free_operator;
    /** CG for the matrix-free operator with Jacobi ('Method = cg'). */
    JacobiCg jacobi_cg;
    /** The owned rows of the current partition. */
    IndexSet                             owned;
    TrilinosWrappers::MPI::Vector        solution, rhs, residual;
    TrilinosWrappers::PreconditionJacobi jacobi;
    TrilinosWrappers::PreconditionAMG    amg;
    /** Whether the AMG hierarchy must be rebuilt before the next solve. */
    bool amg_stale = true;
    /** Iterations of the first solve after the last AMG build. */
    unsigned int amg_fresh_iterations = 0;
    /** Whether the vectors exist for the current row partition. */
    bool         have_vectors    = false;
    unsigned int previous_offset = 0, previous_n_global = 0;
    /** This solve: the constant mode regularised ('mean'), and the rank-one term's sigma. */
    bool   fix_mean = false;
    double sigma    = 0;
    /** The right-hand side of every owned row (scratch). */
    std::vector<double> rhs_values;
  };



  PressureSolver::PressureSolver(const MPI_Comm comm, const PressureSolverParameters &parameters)
    : impl(std::make_unique<Implementation>())
  {
    impl->communicator = comm;
    impl->parameters   = parameters;
  }



  PressureSolver::~PressureSolver() = default;



  PressureSolver::Result
  PressureSolver::solve(const NeighbourList &nl, const operators::LaplacianWeights &weights,
                        const CandidateSet &candidates, const std::vector<unsigned int> &rows,
                        const std::vector<unsigned int> &ids, const std::vector<double> &b, const bool pin,
                        std::vector<double> &pressure, TimerOutput &timer, const std::vector<char> *dirichlet)
  {
    Implementation    &d        = *impl;
    const unsigned int n_local  = nl.n_particles();
    const unsigned int n_global = Utilities::MPI::sum(n_local, d.communicator);
    unsigned int       offset   = std::numeric_limits<unsigned int>::max();
    for (unsigned int i = 0; i < n_local; ++i)
      offset = std::min(offset, rows[i]);
    if (n_local == 0)
      offset = 0;
    Result result;

    // The particle with the smallest global id sets the constant: its row
    // is pinned to p = 0 ('pin'), or the solution of the regularised system is
    // shifted to p = 0 there ('mean').
    // (AMG always pins: ML's coarse levels need a regular matrix.)
    d.fix_mean = pin && d.parameters.null_space == NullSpace::mean &&
                 d.parameters.preconditioner != Preconditioner::amg;
    unsigned int local_min = std::numeric_limits<unsigned int>::max();
    for (unsigned int i = 0; i < n_local; ++i)
      local_min = std::min(local_min, ids[i]);
    const unsigned int gauge_id  = pin ? Utilities::MPI::min(local_min, d.communicator) :
                                         std::numeric_limits<unsigned int>::max();
    const unsigned int pinned_id = d.fix_mean ? std::numeric_limits<unsigned int>::max() : gauge_id;

    {
      TimerOutput::Scope scope(timer, "pressure assembly");
      d.rhs_values.resize(n_local);
      const bool use_matrix = !d.parameters.matrix_free || d.parameters.preconditioner == Preconditioner::amg;
      d.update_partition(n_local, offset, n_global);
      // with Jacobi a superset with stored zeros is allowed: a stored zero
      // changes neither the products, which Epetra and PpeMatrix::vmult()
      // sum in storage order, nor the diagonal; AMG's aggregation sees the graph
      const PpeMatrix::Rows r{nl,       weights,   candidates,
                              rows,     ids,       b,
                              offset,   pinned_id, d.parameters.preconditioner != Preconditioner::amg,
                              dirichlet};
      if (use_matrix)
        d.assemble_matrix(r, result);
      if (d.parameters.matrix_free)
        d.assemble_matrix_free(r, use_matrix);
      // Without a Dirichlet part the system is singular with the constants as
      // null space: remove the mean of the right-hand side (after the mirror
      // terms), then either pin one particle or give the constant mode a
      // finite eigenvalue (the solve below).
      if (pin)
        d.remove_rhs_mean(ids, pinned_id, n_global);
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
      const double       b_norm = d.rhs.l2_norm();
      if (d.parameters.initial_guess == InitialGuess::zero)
        d.solution = 0;
      if (b_norm == 0)
        {
          d.solution        = 0;
          result.iterations = 0;
          result.residual   = 0;
        }
      else
        d.solve_system(b_norm, n_local, n_global, rows, result);
      const double *solution_local = d.solution.begin();
      double        gauge          = 0;
      if (d.fix_mean)
        {
          for (unsigned int i = 0; i < n_local; ++i)
            if (ids[i] == gauge_id)
              gauge = solution_local[rows[i] - offset];
          gauge = Utilities::MPI::sum(gauge, d.communicator);
        }
      for (unsigned int i = 0; i < n_local; ++i)
        pressure[i] = solution_local[rows[i] - offset] - gauge;
    }
    return result;
  }



  void
  PressureSolver::Implementation::update_partition(const unsigned int n_local, const unsigned int offset,
                                                   const unsigned int n_global)
  {
    // the vectors (and any matrix) follow the row partition
    // (decided together: the reinit below is collective, and another
    // rank's count may change while this rank's offset stays)
    const int partition_changed = Utilities::MPI::max(
      (!have_vectors || offset != previous_offset || n_global != previous_n_global) ? 1 : 0, communicator);
    if (!partition_changed)
      return;
    owned = IndexSet(n_global);
    owned.add_range(offset, offset + n_local);
    owned.compress();
    rhs.reinit(owned, communicator);
    solution.reinit(owned, communicator);
    residual.reinit(owned, communicator);
    have_vectors      = true;
    previous_offset   = offset;
    previous_n_global = n_global;
    amg.clear();
    matrix.clear();
  }



  void
  PressureSolver::Implementation::assemble_matrix(const PpeMatrix::Rows &r, Result &result)
  {
    int changed = !matrix.has_structure() ? 1 : 0;
    if (!changed)
      changed = matrix.fill(r, rhs_values) ? 0 : 1;
    changed = Utilities::MPI::max(changed, communicator);
    if (changed)
      {
        // release the AMG hierarchy that refers to the old matrix first, so
        // that the old and the new one never coexist
        amg.clear();
        matrix.rebuild(r, owned, communicator, rhs_values);
        result.structure_rebuilt = true;
        amg_stale                = true; // the hierarchy refers to the replaced matrix
      }
  }



  void
  PressureSolver::Implementation::assemble_matrix_free(const PpeMatrix::Rows &r, const bool use_matrix)
  {
    const NeighbourList &nl           = r.nl;
    const unsigned int   n_local      = nl.n_particles();
    int                  pinned_local = -1;
    for (unsigned int i = 0; i < n_local; ++i)
      if (r.ids[i] == r.pinned_id)
        pinned_local = i;
    matrix_free_operator.reinit(nl, r.weights, r.candidates, r.rows, r.offset, pinned_local, rhs,
                                parameters.single_precision_operator, r.dirichlet);
    if (use_matrix)
      return;
    // the mirrors' pressure offsets (none in a periodic box: skip the pair loop)
    const auto &offsets    = r.candidates.pressure_offset;
    const bool  any_offset = std::any_of(offsets.begin(), offsets.end(), [](const double p) { return p != 0; });
    for (unsigned int i = 0; i < n_local; ++i)
      {
        double rhs_i = r.rhs[i];
        if (any_offset)
          for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
            rhs_i -= matrix_free_operator.weight(k) * offsets[nl.neighbour[k]];
        rhs_values[i] = static_cast<int>(i) == pinned_local || (r.dirichlet != nullptr && (*r.dirichlet)[i]) ? 0.0 :
                                                                                                               rhs_i;
      }
  }



  void
  PressureSolver::Implementation::remove_rhs_mean(const std::vector<unsigned int> &ids, const unsigned int pinned_id,
                                                  const unsigned int n_global)
  {
    const unsigned int n_local = rhs_values.size();
    double             sum     = 0;
    for (unsigned int i = 0; i < n_local; ++i)
      if (ids[i] != pinned_id)
        sum += rhs_values[i];
    const unsigned int n_rows = fix_mean ? n_global : n_global - 1;
    const double       mean   = Utilities::MPI::sum(sum, communicator) / std::max(1u, n_rows);
    for (unsigned int i = 0; i < n_local; ++i)
      if (ids[i] != pinned_id)
        rhs_values[i] -= mean;
  }



  void
  PressureSolver::Implementation::apply(TrilinosWrappers::MPI::Vector       &dst,
                                        const TrilinosWrappers::MPI::Vector &src) const
  {
    if (parameters.matrix_free)
      matrix_free_operator.vmult(dst, src);
    else
      matrix.vmult(dst, src);
    if (fix_mean)
      dst.add(sigma * src.mean_value());
  }



  void
  PressureSolver::Implementation::solve_system(const double b_norm, const unsigned int n_local,
                                               const unsigned int n_global, const std::vector<unsigned int> &rows,
                                               Result &result)
  {
    // 'mean': the constant mode, which A maps to zero, is given the
    // eigenvalue sigma (the mean diagonal entry, so that it is no worse
    // conditioned than the rest) by the rank-one term sigma mean(x) 1. The
    // system is then regular, and with V^T A = 0 its solution satisfies
    // A x = b - (V^T b / V^T 1) 1: the right-hand side made compatible with
    // the left null vector V, whatever A's symmetry.
    sigma = 0;
    if (fix_mean)
      {
        double local = 0;
        if (parameters.matrix_free)
          local = matrix_free_operator.diagonal_sum();
        else
          for (unsigned int i = 0; i < n_local; ++i)
            local += matrix.trilinos_matrix().diag_element(rows[i]);
        sigma = Utilities::MPI::sum(local, communicator) / std::max(1u, n_global);
      }
    // BiCGStab (or CG) checks its recursively updated residual (deal.II's
    // BiCGStab by default recomputes b - Ax in every iteration, a third
    // operator product); the true residual is computed afterwards, and while
    // it misses the tolerance the solve continues from where it stopped (at
    // most twice, within the iteration limit).
    const double target = parameters.tolerance * b_norm;
    result.iterations   = 0;
    for (unsigned int attempt = 0;; ++attempt)
      {
        SolverControl control(parameters.maximum_iterations - result.iterations, target, false, false);
        bool          stopped = false;
        try
          {
            run_krylov(control, target, n_global);
          }
        catch (const SolverControl::NoConvergence &)
          {
            stopped   = true;
            amg_stale = true;
          }
        result.iterations += control.last_step();
        apply(residual, solution);
        residual -= rhs;
        const double true_residual = residual.l2_norm();
        result.residual            = true_residual / b_norm;
        if (true_residual <= target * 1.01)
          break;
        if (stopped || attempt == 2 || result.iterations >= parameters.maximum_iterations)
          {
            result.converged = false;
            break;
          }
      }
  }



  void
  PressureSolver::Implementation::run_krylov(SolverControl &control, const double target, const unsigned int n_global)
  {
    // the operator the Krylov solver sees: A, or ('mean') A + sigma 1 mean(.)
    struct SystemOperator
    {
      const Implementation &solver;
      void
      vmult(TrilinosWrappers::MPI::Vector &dst, const TrilinosWrappers::MPI::Vector &src) const
      {
        solver.apply(dst, src);
      }
    } system_operator{*this};
    // the point-Jacobi preconditioner without a matrix
    struct MatrixFreeJacobi
    {
      const MatrixFreeLaplacian &op;
      void
      vmult(TrilinosWrappers::MPI::Vector &dst, const TrilinosWrappers::MPI::Vector &src) const
      {
        op.apply_jacobi(dst, src);
      }
    } matrix_free_jacobi{matrix_free_operator};
    const auto solve = [&](const auto &preconditioner) {
      if (parameters.method == KrylovMethod::cg)
        {
          // symmetric operator (checked with the parameters)
          SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
          cg.solve(system_operator, solution, rhs, preconditioner);
        }
      else
        {
          SolverBicgstab<TrilinosWrappers::MPI::Vector> bicgstab(
            control, SolverBicgstab<TrilinosWrappers::MPI::Vector>::AdditionalData(false));
          bicgstab.solve(system_operator, solution, rhs, preconditioner);
        }
    };
    if (parameters.preconditioner == Preconditioner::amg)
      {
        TrilinosWrappers::PreconditionAMG::AdditionalData data;
        data.elliptic              = true;
        data.higher_order_elements = false;
        data.smoother_sweeps       = 2;
        data.aggregation_threshold = 0.02;
        // The hierarchy is kept while the matrix structure is unchanged (the
        // values change a little from step to step): it is rebuilt when the
        // structure changes or when the iteration count has doubled (and
        // grown by 10) since the last build.
        const bool rebuild = amg_stale;
        if (rebuild)
          {
            amg.initialize(matrix.trilinos_matrix(), data);
            amg_stale = false;
          }
        solve(amg);
        if (rebuild)
          amg_fresh_iterations = control.last_step();
        else if (control.last_step() > std::max(2 * amg_fresh_iterations, amg_fresh_iterations + 10))
          amg_stale = true;
      }
    else if (parameters.matrix_free && parameters.method == KrylovMethod::cg)
      {
        // fused vector operations (jacobi_cg.h); the same iteration as SolverCG
        const JacobiCgResult cg = jacobi_cg.solve(matrix_free_operator, fix_mean ? sigma : 0.0, n_global, solution, rhs,
                                                  target, control.max_steps(), communicator);
        if (control.check(cg.iterations, cg.residual) != SolverControl::success)
          throw SolverControl::NoConvergence(cg.iterations, cg.residual);
      }
    else if (parameters.matrix_free)
      solve(matrix_free_jacobi);
    else
      {
        jacobi.initialize(matrix.trilinos_matrix());
        solve(jacobi);
      }
  }
} // namespace veisph
