// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_pressure_pressure_solver_parameters_h
#define veisph_pressure_pressure_solver_parameters_h

#include <veisph/core/selection.h>

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  struct DiscretisationParameters;
  struct GeometryParameters;

  /** Where each pressure solve starts ('Pressure solver/Initial guess'). */
  enum class InitialGuess
  {
    /** The previous step's pressure. */
    previous,
    /** Zero (the reference code). */
    zero,
    /** 2 p^n - p^(n-1); particles then also store p^(n-1). */
    extrapolated
  };

  /** What a solve that misses the tolerance does ('Pressure solver/On non-convergence'). */
  enum class OnNonConvergence
  {
    stop,
    warn
  };

  /** The preconditioner ('Pressure solver/Preconditioner'). */
  enum class Preconditioner
  {
    jacobi,
    amg
  };

  /** How the constant null space of a closed domain is handled ('Pressure solver/Null space'). */
  enum class NullSpace
  {
    /** A rank-one term sigma mean(p) gives the constant mode a finite eigenvalue. */
    mean,
    /** One particle's pressure is fixed. */
    pin
  };

  /** The Krylov method ('Pressure solver/Method'). */
  enum class KrylovMethod
  {
    bicgstab,
    /** Conjugate gradients: symmetric operators only. */
    cg
  };

  extern const Selection<InitialGuess>     initial_guess_names;
  extern const Selection<OnNonConvergence> on_non_convergence_names;
  extern const Selection<Preconditioner>   preconditioner_names;
  extern const Selection<NullSpace>        null_space_names;
  extern const Selection<KrylovMethod>     krylov_method_names;

  /** Subsection Pressure solver. */
  struct PressureSolverParameters
  {
    double           tolerance          = 1e-8;
    unsigned int     maximum_iterations = 1000;
    InitialGuess     initial_guess      = InitialGuess::previous;
    OnNonConvergence on_failure         = OnNonConvergence::stop;
    Preconditioner   preconditioner     = Preconditioner::jacobi;
    /** Apply the operator from the neighbour list (true) or as an assembled matrix. */
    bool         matrix_free = true;
    NullSpace    null_space  = NullSpace::mean;
    KrylovMethod method      = KrylovMethod::bicgstab;
    /** Matrix-free operator: pair weights stored in float (vectors and sums stay double). */
    bool single_precision_operator = false;

    /** Declare the entries of subsection Pressure solver. */
    static void
    declare(dealii::ParameterHandler &prm);

    /**
     * Read and check them; 'Method = cg' is checked against the pressure
     * Laplacian of @p discretisation and the circles of @p geometry (it
     * needs a symmetric operator). @p source names the input in messages.
     */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source, const DiscretisationParameters &discretisation,
          const GeometryParameters &geometry);
  };
} // namespace veisph

#endif
