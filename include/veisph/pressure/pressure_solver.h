// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_pressure_pressure_solver_h
#define veisph_pressure_pressure_solver_h

#include <deal.II/base/mpi.h>

#include <veisph/boundary/candidates.h>
#include <veisph/pressure/pressure_solver_parameters.h>
#include <veisph/sph/neighbour_list.h>
#include <veisph/sph/operators.h>

#include <memory>
#include <vector>

namespace dealii
{
  class TimerOutput;
}

namespace veisph
{
  /**
   * The pressure Poisson equation <lap p>_i = b_i, one row per owned
   * particle: row i has diagonal -sum_j L_ij and L_ij in the column of the
   * source particle of neighbour j (mirrors and periodic images fold into
   * their parent's column); a mirror's known pressure offset moves to the
   * right-hand side, b_i -= L_ij dp_j. The operator is applied from the
   * neighbour list (MatrixFreeLaplacian, the default) or as an assembled
   * Trilinos matrix (PpeMatrix; always for AMG).
   *
   * Solved with deal.II's SolverBicgstab or, where the operator is
   * symmetric, conjugate gradients ('Pressure solver/Method'), on Trilinos
   * vectors, with point Jacobi or ML AMG (AztecOO's BiCGStab with Jacobi is
   * broken in deal.II 9.4, see doc/design.md). Without open patches the
   * pressure is determined up to a constant: by default ('Null space =
   * mean') the constant mode gets the mean diagonal entry as its eigenvalue
   * through the rank-one term sigma mean(p) 1, so the system is regular and
   * no worse conditioned than its other modes; with 'pin' the particle with
   * the smallest global id is pinned to p = 0 (its row becomes the
   * identity). The output pressure is zero at that particle either way. The
   * Krylov solver checks its recursive residual; the true residual
   * |Ap - b|/|b| is computed after every solve, and the solve continues
   * while it misses the tolerance.
   */
  class PressureSolver
  {
  public:
    struct Result
    {
      unsigned int iterations = 0;
      double       residual   = 0;
      bool         converged  = true;
      /** Whether the matrix structure had to be rebuilt in this solve. */
      bool structure_rebuilt = false;
    };

    PressureSolver(const MPI_Comm comm, const PressureSolverParameters &parameters);
    ~PressureSolver();

    /**
     * Assemble and solve with the pair weights @p laplacian_weights (stored
     * per neighbour-list pair or formed during the assembly; the values go
     * straight from the pair loop into the matrix). @p rhs holds b_i per owned particle (without the
     * mirror terms), @p rows the global row of every real particle, and
     * @p pressure the initial guess on entry and the solution on exit (owned
     * particles only). @p pin: whether to fix the constant. @p dirichlet
     * (nullptr: none): per real particle (owned, then ghosts), 1 where the
     * pressure is fixed to 0 (free-surface particles): such a row is the
     * identity with a zero right-hand side, and its column is eliminated
     * from the other rows (the value is 0, so nothing moves to their
     * right-hand sides but the mirrors' pressure offsets). The operator
     * stays symmetric where it was.
     */
    Result
    solve(const NeighbourList &nl, const operators::LaplacianWeights &laplacian_weights, const CandidateSet &candidates,
          const std::vector<unsigned int> &rows, const std::vector<unsigned int> &ids, const std::vector<double> &rhs,
          const bool pin, std::vector<double> &pressure, dealii::TimerOutput &timer,
          const std::vector<char> *dirichlet = nullptr);

  private:
    struct Implementation;
    std::unique_ptr<Implementation> impl;
  };
} // namespace veisph

#endif
