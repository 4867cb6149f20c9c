// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/utilities.h>

#include <veisph/simulation/shifting.h>

#include <algorithm>

namespace veisph
{
  Shifting::Shifting(const MPI_Comm comm, const ShiftingParameters &parameters, const Kernel &kernel, const double dx)
    : communicator(comm)
    , parameters(parameters)
    , h(kernel.smoothing_length())
  {
    gradient.tensile_coefficient = parameters.tensile_coefficient;
    gradient.tensile_exponent    = parameters.tensile_exponent;
    gradient.reference_value     = kernel.value(dx);
  }



  ConcentrationGradient *
  Shifting::concentration_gradient()
  {
    return parameters.enable ? &gradient : nullptr;
  }



  double
  Shifting::compute_displacement(const double dt, const double cfl_bound, const unsigned int n_local,
                                 std::vector<Vector2> &delta_r) const
  {
    delta_r.assign(n_local, Vector2());
    double local_max = 0;
    if (parameters.enable)
      {
        // 'advective': the shift per step in proportion to dt / dt_CFL (at
        // most 1), so that the shifting per unit time does not grow where
        // the viscous or another limit makes the steps shorter
        const double D = parameters.coefficient * h * h *
                         (parameters.diffusion == ShiftingDiffusion::advective ? std::min(1.0, dt / cfl_bound) : 1.0);
        const double limit = parameters.maximum_shift * h;
        for (unsigned int i = 0; i < n_local; ++i)
          {
            // grad C, formed by the neighbour search
            Vector2      dr  = -D * gradient.value[i];
            const double len = dr.norm();
            if (len > limit)
              dr *= limit / len;
            delta_r[i] = dr;
            local_max  = std::max(local_max, dr.norm());
          }
      }
    return dealii::Utilities::MPI::max(local_max, communicator);
  }
} // namespace veisph
