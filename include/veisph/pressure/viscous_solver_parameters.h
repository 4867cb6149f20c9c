// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_pressure_viscous_solver_parameters_h
#define veisph_pressure_viscous_solver_parameters_h

#include <veisph/core/selection.h>
#include <veisph/pressure/pressure_solver_parameters.h>

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /** The Krylov method of the implicit viscous system ('Viscous solver/Method'). */
  enum class ViscousKrylovMethod
  {
    cg,
    bicgstab,
    gmres
  };

  /** The names of ViscousKrylovMethod in the case file: "cg", "bicgstab", "gmres". */
  extern const Selection<ViscousKrylovMethod> viscous_krylov_method_names;

  /**
   * Subsection Viscous solver: the linear solver of the implicit viscous
   * step ('Time/Viscous scheme = implicit' or 'crank-nicolson'; the entries
   * are read but unused with 'explicit').
   */
  struct ViscousSolverParameters
  {
    double              tolerance          = 1e-10;
    unsigned int        maximum_iterations = 500;
    ViscousKrylovMethod method             = ViscousKrylovMethod::bicgstab;
    /** Point Jacobi or ML AMG (the names of 'Pressure solver/Preconditioner'). */
    Preconditioner preconditioner = Preconditioner::jacobi;

    /** Declare the entries of subsection Viscous solver. */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check them; @p source names the input in messages. */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source);
  };
} // namespace veisph

#endif
