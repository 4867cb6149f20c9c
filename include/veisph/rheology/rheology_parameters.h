// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_rheology_rheology_parameters_h
#define veisph_rheology_rheology_parameters_h

#include <veisph/core/selection.h>
#include <veisph/rheology/constitutive_model.h>

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  struct PhysicsParameters;

  /** Which field the conformation update evolves ('Physics/Conformation formulation'). */
  enum class ConformationFormulation
  {
    /** Psi = log A (Fattal & Kupferman). */
    log,
    /** A itself, explicitly (for comparison). */
    plain
  };

  /** The names of ConformationFormulation in the case file. */
  extern const Selection<ConformationFormulation> conformation_formulation_names;

  /** The polymer stress of mirror particles ('Physics/Mirror stress'). */
  enum class MirrorStress
  {
    /** Taylor extension of the source's stress with its previous-step gradient. */
    extrapolate,
    /** The source's stress unchanged. */
    copy,
    /** The reference code's rule: the normal row negated in the wall frame. */
    reflect
  };

  /** The names of MirrorStress in the case file. */
  extern const Selection<MirrorStress> mirror_stress_names;

  /**
   * The rheology entries of subsection Physics: the constitutive model (its
   * own entries are declared by ConstitutiveModel), the conformation
   * formulation, EVSS, the mirror stress and the stabilisations.
   */
  struct RheologyParameters
  {
    ConstitutiveModel       model;
    double                  evss_alpha                  = 0;
    ConformationFormulation formulation                 = ConformationFormulation::log;
    MirrorStress            mirror_stress               = MirrorStress::extrapolate;
    bool                    ale_conformation_correction = false;
    /** kappa of + kappa lap Psi (or lap A) in the conformation equation. */
    double conformation_diffusivity = 0;

    /** Declare the rheology entries of subsection Physics. */
    static void
    declare(dealii::ParameterHandler &prm);

    /**
     * Read and check them against the flow entries @p physics (a viscoelastic
     * model needs El > 0 and beta < 1); @p source names the input in messages.
     */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source, const PhysicsParameters &physics);
  };
} // namespace veisph

#endif
