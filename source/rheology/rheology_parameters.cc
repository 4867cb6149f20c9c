// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>

#include <veisph/core/input_error.h>
#include <veisph/core/physics_parameters.h>
#include <veisph/rheology/rheology_parameters.h>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  const Selection<ConformationFormulation> conformation_formulation_names{{"log", ConformationFormulation::log},
                                                                          {"plain", ConformationFormulation::plain}};
  const Selection<MirrorStress>            mirror_stress_names{{"extrapolate", MirrorStress::extrapolate},
                                                    {"copy", MirrorStress::copy},
                                                    {"reflect", MirrorStress::reflect}};



  void
  RheologyParameters::declare(ParameterHandler &prm)
  {
    ConstitutiveModel::declare_parameters(prm);
    prm.enter_subsection("Physics");
    {
      prm.declare_entry("EVSS alpha", "0", Patterns::Double(0),
                        "alpha_evss of the elasto-viscous stress splitting (VEISPH description, section III): "
                        "solvent viscosity (beta + alpha)/Re, polymer term div(tau_p - alpha Wi/(1-beta) (grad u + "
                        "grad u^T)). 0 switches it off.");
      prm.declare_entry("Mirror stress", "extrapolate", Patterns::Selection(mirror_stress_names.pattern()),
                        "Polymer stress of mirror particles: 'extrapolate' (Taylor extension of the source's stress "
                        "with its previous-step gradient; the constitutive equation takes no wall condition), "
                        "'copy' (the source's stress unchanged: zero normal gradient, no lagged gradient) or "
                        "'reflect' (the reference code's rule: normal row negated in the wall frame).");
      prm.declare_entry("Conformation formulation", "log",
                        Patterns::Selection(conformation_formulation_names.pattern()),
                        "Evolve the matrix logarithm of A (Fattal & Kupferman) or A itself (for comparison).");
      prm.declare_entry("Conformation diffusivity", "0", Patterns::Double(0),
                        "Artificial diffusivity kappa of the conformation equation (of Psi = log A with the log "
                        "formulation, of A with the plain one): + kappa lap Psi, explicit, with Morris weights "
                        "(and the time-step limit dt <= C h^2 / kappa with Time/Viscous coefficient C); "
                        "mirrors and images copy their source (zero normal gradient at walls). A stabilisation "
                        "(Sureshkumar & Beris 1995) that changes the solution: 0 (the default) leaves the model "
                        "unchanged; doc/benchmarks.md measures its cost in the Oldroyd-B start-up.");
      prm.declare_entry("ALE conformation correction", "false", Patterns::Bool(),
                        "Include the shifting correction u_s . grad Psi of the conformation equation (of grad A "
                        "with the plain formulation): the conformation is carried to the shifted position (the "
                        "reference code has it disabled). Off by default: in the Oldroyd-B start-up it changed the "
                        "mean velocity error by +0.5% (dx = 1/30) and +1.8% (1/40), i.e. not measurably better "
                        "(doc/benchmarks.md). Where the shifting moves particles across curved streamlines it is "
                        "needed: the Oldroyd-B Taylor-Couette conformation converges only with it (A_rtheta "
                        "relative L2 9.5e-4 at dx = 1/30, 1.2e-2 without).");
    }
    prm.leave_subsection();
  }



  void
  RheologyParameters::parse(ParameterHandler &prm, const std::string &source, const PhysicsParameters &physics)
  {
    prm.enter_subsection("Physics");
    const bool viscoelastic = ConstitutiveModel::type_names.parse(prm.get("Constitutive model")) !=
                              ConstitutiveModel::Type::newtonian;
    evss_alpha                  = prm.get_double("EVSS alpha");
    formulation                 = conformation_formulation_names.parse(prm.get("Conformation formulation"));
    mirror_stress               = mirror_stress_names.parse(prm.get("Mirror stress"));
    ale_conformation_correction = prm.get_bool("ALE conformation correction");
    conformation_diffusivity    = prm.get_double("Conformation diffusivity");
    prm.leave_subsection();
    if (viscoelastic)
      {
        if (!(physics.weissenberg_number() > 0))
          input_error(source, "Physics", physics.weissenberg_given ? "Weissenberg number" : "Elasticity number",
                      "a viscoelastic model needs Wi = El Re > 0 (the relaxation time)");
        if (!(physics.viscosity_ratio < 1))
          input_error(source, "Physics", "Viscosity ratio",
                      "a viscoelastic model needs beta < 1 (beta = 1 leaves no polymer viscosity)");
      }
    else if (evss_alpha > 0)
      input_error(source, "Physics", "EVSS alpha", "applies to viscoelastic models only; set it to 0");
    else if (conformation_diffusivity > 0)
      input_error(source, "Physics", "Conformation diffusivity", "applies to viscoelastic models only; set it to 0");
    model = ConstitutiveModel::parse_parameters(prm, source);
  }
} // namespace veisph
