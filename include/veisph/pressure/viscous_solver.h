// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_pressure_viscous_solver_h
#define veisph_pressure_viscous_solver_h

#include <deal.II/base/mpi.h>

#include <veisph/boundary/candidates.h>
#include <veisph/pressure/viscous_solver_parameters.h>
#include <veisph/sph/neighbour_list.h>

#include <memory>
#include <vector>

namespace dealii
{
  class TimerOutput;
}

namespace veisph
{
  /**
   * The vector Helmholtz system of the implicit viscous step
   * ('Time/Viscous scheme'): for every owned particle i and component a,
   *
   *   u_i,a - c sum_k L_k ((M_k u_s(k))_a + b_k,a - u_i,a) = r_i,a,
   *
   * summed over the pairs k of i's neighbour list with the stored Laplacian
   * weights L_k (NeighbourList::L), where the neighbour candidate of pair k
   * carries its source particle's velocity mapped as M_k u_s(k) + b_k
   * (CandidateSet: identity for reals and periodic images, reflections for
   * wall mirrors). c is dt nu (backward Euler) or dt nu / 2
   * (Crank-Nicolson). The 2N unknowns of the owned particles are numbered
   * 2 row + a with the PPE's row of each particle (RealParticles::row, in
   * the order of the ids), so ghost particles are columns of other ranks;
   * a mirror's 2x2 map couples the two components, its offset b_k goes to
   * the right-hand side, and mirrors and images fold into their source's
   * columns. The matrix is a TrilinosWrappers::SparseMatrix whose structure
   * is kept while every row has the same columns as in the step before.
   *
   * Solved with deal.II's CG, BiCGStab or GMRES on Trilinos vectors with
   * point Jacobi or ML AMG ('Viscous solver'); the true residual |Au - r|/|r|
   * is checked after the Krylov solve, which continues (at most twice) while
   * it misses the tolerance.
   */
  class ViscousSolver
  {
  public:
    struct Result
    {
      unsigned int iterations = 0;
      double       residual   = 0;
      bool         converged  = true;
      /** Whether the matrix structure was rebuilt in this solve. */
      bool structure_rebuilt = false;
    };

    ViscousSolver(const MPI_Comm comm, const ViscousSolverParameters &parameters);
    ~ViscousSolver();

    /**
     * Assemble and solve the system above with @p coefficient = c for the
     * owned particles of @p nl. @p rows holds the global row of every real
     * particle, @p rhs r_i per owned particle (without the mirror offsets),
     * and @p velocity the initial guess on entry and the solution on exit
     * (owned particles; the vector may be longer). Collective.
     */
    Result
    solve(const NeighbourList &nl, const CandidateSet &candidates, const std::vector<unsigned int> &rows,
          const double coefficient, const std::vector<Vector2> &rhs, std::vector<Vector2> &velocity,
          dealii::TimerOutput &timer);

  private:
    struct Implementation;
    std::unique_ptr<Implementation> impl;
  };
} // namespace veisph

#endif
