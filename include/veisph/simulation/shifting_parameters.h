// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_simulation_shifting_parameters_h
#define veisph_simulation_shifting_parameters_h

#include <veisph/core/selection.h>

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /** How the shifting diffusivity follows the time step ('Shifting/Diffusion'). */
  enum class ShiftingDiffusion
  {
    /** D = C h^2 per step (Lind et al. 2012, the reference). */
    fixed,
    /** D = C h^2 min(1, dt / dt_CFL). */
    advective
  };

  /** The names of ShiftingDiffusion in the case file. */
  extern const Selection<ShiftingDiffusion> shifting_diffusion_names;

  /** Subsection Shifting: Fickian particle shifting. */
  struct ShiftingParameters
  {
    bool              enable              = true;
    double            coefficient         = 0.25;
    double            tensile_coefficient = 0.25;
    double            tensile_exponent    = 4;
    double            maximum_shift       = 0.1;
    ShiftingDiffusion diffusion           = ShiftingDiffusion::fixed;

    /** Declare the entries of subsection Shifting. */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check them; @p source names the input in messages. */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source);
  };
} // namespace veisph

#endif
