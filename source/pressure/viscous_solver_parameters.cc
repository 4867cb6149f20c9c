// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>

#include <veisph/core/input_error.h>
#include <veisph/pressure/viscous_solver_parameters.h>

#include <sstream>
#include <string>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  const Selection<ViscousKrylovMethod> viscous_krylov_method_names{{"cg", ViscousKrylovMethod::cg},
                                                                   {"bicgstab", ViscousKrylovMethod::bicgstab},
                                                                   {"gmres", ViscousKrylovMethod::gmres}};



  void
  ViscousSolverParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Viscous solver");
    {
      prm.declare_entry("Tolerance", "1e-10", Patterns::Double(0),
                        "Implicit viscous step ('Time/Viscous scheme = implicit' or 'crank-nicolson'): relative "
                        "residual |Au-b|/|b| of the vector Helmholtz system to reach, in (0, 1). A solve that misses "
                        "it stops the run (the last good state is kept).");
      prm.declare_entry("Maximum iterations", "500", Patterns::Integer(1),
                        "Iteration limit of the Krylov solver of the implicit viscous step, per step.");
      prm.declare_entry("Method", "bicgstab", Patterns::Selection(viscous_krylov_method_names.pattern()),
                        "Krylov method of the implicit viscous step. The operator I - dt nu <lap> is not symmetric "
                        "with the consistent Laplacian (nor with circle mirrors); 'cg' is not guaranteed there "
                        "(doc/benchmarks.md, 'Implicit viscous step', has the measured iteration counts); "
                        "'gmres' restarts every 30 iterations.");
      prm.declare_entry("Preconditioner", "jacobi", Patterns::Selection(preconditioner_names.pattern()),
                        "Preconditioner of the implicit viscous step: point Jacobi or Trilinos ML algebraic "
                        "multigrid (rebuilt every step, with one constant mode per velocity component).");
    }
    prm.leave_subsection();
  }



  void
  ViscousSolverParameters::parse(ParameterHandler &prm, const std::string &source)
  {
    prm.enter_subsection("Viscous solver");
    tolerance          = prm.get_double("Tolerance");
    maximum_iterations = prm.get_integer("Maximum iterations");
    method             = viscous_krylov_method_names.parse(prm.get("Method"));
    preconditioner     = preconditioner_names.parse(prm.get("Preconditioner"));
    prm.leave_subsection();
    if (!(tolerance > 0 && tolerance < 1))
      {
        std::ostringstream what;
        what << "is " << tolerance << "; must lie in (0, 1)";
        input_error(source, "Viscous solver", "Tolerance", what.str());
      }
  }
} // namespace veisph
