// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>

#include <veisph/boundary/geometry_parameters.h>
#include <veisph/core/input_error.h>
#include <veisph/pressure/pressure_solver_parameters.h>
#include <veisph/sph/discretisation_parameters.h>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  const Selection<InitialGuess>     initial_guess_names{{"previous", InitialGuess::previous},
                                                    {"zero", InitialGuess::zero},
                                                    {"extrapolated", InitialGuess::extrapolated}};
  const Selection<OnNonConvergence> on_non_convergence_names{{"stop", OnNonConvergence::stop},
                                                             {"warn", OnNonConvergence::warn}};
  const Selection<Preconditioner>   preconditioner_names{{"jacobi", Preconditioner::jacobi},
                                                       {"amg", Preconditioner::amg}};
  const Selection<NullSpace>        null_space_names{{"mean", NullSpace::mean}, {"pin", NullSpace::pin}};
  const Selection<KrylovMethod>     krylov_method_names{{"bicgstab", KrylovMethod::bicgstab}, {"cg", KrylovMethod::cg}};



  namespace
  {
    /** 'Operator': "matrix-free" (true) or "matrix" (false). */
    const Selection<bool> matrix_free_names{{"matrix-free", true}, {"matrix", false}};
  } // namespace



  void
  PressureSolverParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Pressure solver");
    {
      prm.declare_entry("Tolerance", "1e-8", Patterns::Double(0), "Relative residual |Ap-b|/|b| to reach.");
      prm.declare_entry("Maximum iterations", "1000", Patterns::Integer(1),
                        "Iteration limit of the Krylov solver (BiCGStab or CG) per step.");
      prm.declare_entry(
        "Initial guess", "previous", Patterns::Selection(initial_guess_names.pattern()),
        "Start the Krylov solver from the previous step's pressure, from zero (the reference), or from the "
        "linear extrapolation 2 p^n - p^(n-1) of the last two (particles then also store "
        "p^(n-1)).");
      prm.declare_entry("On non-convergence", "stop", Patterns::Selection(on_non_convergence_names.pattern()),
                        "What a pressure solve that misses the tolerance does.");
      prm.declare_entry("Preconditioner", "jacobi", Patterns::Selection(preconditioner_names.pattern()),
                        "Preconditioner of the Krylov solver: point Jacobi (the reference's choice) or Trilinos ML "
                        "algebraic multigrid.");
      prm.declare_entry("Operator", "matrix-free", Patterns::Selection(matrix_free_names.pattern()),
                        "How the Krylov solver applies the PPE operator: straight from the neighbour list "
                        "('matrix-free', no sparse matrix with Jacobi) or as an assembled Trilinos sparse matrix "
                        "('matrix'). AMG always assembles the matrix for its hierarchy.");
      prm.declare_entry("Operator precision", "double", Patterns::Selection(single_precision_names.pattern()),
                        "Storage of the matrix-free operator's pair weights: 'single' keeps a float copy for the "
                        "PPE only (vectors, sums and the diagonal stay double; the diagonal is the negated sum of "
                        "the rounded weights, so the constant null space is kept). The product streams 8 instead "
                        "of 12 bytes per pair; the operator is perturbed at the 1e-7 level per weight "
                        "(doc/design.md, 'The PPE operator's weights in single precision'). Needs 'Operator = "
                        "matrix-free'.");
      prm.declare_entry("Method", "bicgstab", Patterns::Selection(krylov_method_names.pattern()),
                        "Krylov method: BiCGStab (any operator), or conjugate gradients, which need a symmetric "
                        "operator: the Morris pressure Laplacian with walls, periodic pairs and corners only "
                        "(their mirrors are reflections and translations), no circles, no open patches, "
                        "Jacobi and 'Null space = mean'. One operator product per iteration instead of two.");
      prm.declare_entry("Null space", "mean", Patterns::Selection(null_space_names.pattern()),
                        "Without open patches the pressure is fixed only up to a constant. 'mean': the constant "
                        "mode gets a finite eigenvalue (a rank-one term sigma mean(p) in every operator product), "
                        "which keeps the system as well conditioned as the rest of its spectrum and spreads the "
                        "incompatible part of the right-hand side evenly (3x fewer BiCGStab iterations than 'pin'); "
                        "'pin': one particle's pressure is fixed, which puts that part at the pinned particle "
                        "(always used with AMG, whose coarse levels need a regular matrix). Either way the output "
                        "pressure is zero at the particle with the smallest id.");
    }
    prm.leave_subsection();
  }



  void
  PressureSolverParameters::parse(ParameterHandler &prm, const std::string &source,
                                  const DiscretisationParameters &discretisation, const GeometryParameters &geometry)
  {
    prm.enter_subsection("Pressure solver");
    tolerance                 = prm.get_double("Tolerance");
    maximum_iterations        = prm.get_integer("Maximum iterations");
    initial_guess             = initial_guess_names.parse(prm.get("Initial guess"));
    on_failure                = on_non_convergence_names.parse(prm.get("On non-convergence"));
    preconditioner            = preconditioner_names.parse(prm.get("Preconditioner"));
    matrix_free               = matrix_free_names.parse(prm.get("Operator"));
    null_space                = null_space_names.parse(prm.get("Null space"));
    method                    = krylov_method_names.parse(prm.get("Method"));
    single_precision_operator = single_precision_names.parse(prm.get("Operator precision"));
    prm.leave_subsection();
    if (single_precision_operator && !matrix_free)
      input_error(source, "Pressure solver", "Operator precision",
                  "'single' applies to the matrix-free operator only (set 'Operator = matrix-free', or 'Operator "
                  "precision = double' for the assembled matrix)");
    if (!(tolerance > 0 && tolerance < 1))
      input_error(source, "Pressure solver", "Tolerance", "must lie in (0, 1)");
    if (method == KrylovMethod::cg)
      {
        const auto why_not = [&]() -> std::string {
          if (discretisation.pressure_laplacian != operators::LaplacianType::morris)
            return "the consistent pressure Laplacian is not symmetric (use 'Discretisation/Pressure Laplacian = "
                   "morris')";
          if (!geometry.circles.empty())
            return "the mirrors of circles are not reflections, so the operator is not symmetric";
          if (preconditioner != Preconditioner::jacobi)
            return "it is implemented with the Jacobi preconditioner only";
          if (null_space != NullSpace::mean)
            return "a pinned particle makes the operator unsymmetric (use 'Null space = mean')";
          return "";
        };
        const std::string reason = why_not();
        if (!reason.empty())
          input_error(source, "Pressure solver", "Method", "'cg' needs a symmetric operator: " + reason);
      }
  }
} // namespace veisph
