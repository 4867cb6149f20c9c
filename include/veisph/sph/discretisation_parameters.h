// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_sph_discretisation_parameters_h
#define veisph_sph_discretisation_parameters_h

#include <veisph/sph/kernel.h>
#include <veisph/sph/operators.h>

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /** Subsection Discretisation: particle spacing, kernel, Laplacians and pair-weight storage. */
  struct DiscretisationParameters
  {
    double                   particle_spacing       = 1.0 / 30;
    double                   smoothing_length_ratio = 1.3;
    Kernel::Type             kernel                 = Kernel::Type::quintic;
    operators::LaplacianType laplacian              = operators::LaplacianType::consistent;
    /** The PPE's Laplacian ('same' resolves to the viscous one when parsed). */
    operators::LaplacianType pressure_laplacian        = operators::LaplacianType::morris;
    double                   morris_regulariser        = 0.01;
    unsigned int             cell_width_factor         = 0;
    bool                     wall_curvature_correction = true;
    /** 'Least-squares weight = kernel gradient': the consistent Laplacian's fit weighted by -V W'(r)/r. */
    bool gradient_weight = false;
    /** Pair weights stored in single precision ('Pair weight precision = single'). */
    bool single_precision_weights = false;

    /** Declare the entries of subsection Discretisation. */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check them; @p source names the input in messages. */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source);
  };
} // namespace veisph

#endif
