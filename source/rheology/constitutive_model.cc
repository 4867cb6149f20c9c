// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <veisph/core/input_error.h>
#include <veisph/rheology/constitutive_model.h>

#include <cmath>
#include <sstream>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    const SymmetricMatrix2 identity = dealii::unit_symmetric_tensor<dim>();


    /** 1/(1 - tr A/L^2), the FENE spring factor; throws if tr A >= L^2. */
    double
    fene_factor(const SymmetricMatrix2 &A, const double L2, const char *model)
    {
      const double T = dealii::trace(A);
      AssertThrow(T < L2, dealii::ExcMessage(std::string(model) + ": tr A = " + number_to_string(T) +
                                             " >= L^2 = " + number_to_string(L2) +
                                             " (the dumbbells are over-extended; the model needs tr A < L^2)."));
      return L2 / (L2 - T);
    }
  } // namespace



  ConstitutiveModel::ConstitutiveModel(const Type type, const double L2, const double epsilon, const double alpha)
    : model_type(type)
    , L2_value(L2)
    , epsilon_value(epsilon)
    , alpha_value(alpha)
  {
    switch (type)
      {
        case Type::fene_p:
        case Type::fene_cr:
          AssertThrow(std::isfinite(L2) && L2 > 2,
                      dealii::ExcMessage("Constitutive model " + name(type) +
                                         ": the maximum extensibility must satisfy L^2 > 2 (the 2D rest trace); "
                                         "got L^2 = " +
                                         number_to_string(L2) + "."));
          break;
        case Type::linear_ptt:
        case Type::exponential_ptt:
          AssertThrow(std::isfinite(epsilon) && epsilon >= 0,
                      dealii::ExcMessage("Constitutive model " + name(type) +
                                         ": the PTT parameter must satisfy epsilon >= 0; got epsilon = " +
                                         number_to_string(epsilon) + "."));
          break;
        case Type::giesekus:
          AssertThrow(alpha > 0 && alpha <= 0.5,
                      dealii::ExcMessage("Constitutive model giesekus: the mobility must satisfy 0 < alpha <= 0.5; got "
                                         "alpha = " +
                                         number_to_string(alpha) + "."));
          break;
        case Type::newtonian:
        case Type::oldroyd_b:
          break;
      }
  }



  SymmetricMatrix2
  ConstitutiveModel::strain_function(const SymmetricMatrix2 &A) const
  {
    switch (model_type)
      {
        case Type::newtonian:
          return SymmetricMatrix2();
        case Type::fene_p:
          return fene_factor(A, L2_value, "FENE-P") * A - identity;
        case Type::fene_cr:
          return fene_factor(A, L2_value, "FENE-CR") * (A - identity);
        case Type::oldroyd_b:
        case Type::linear_ptt:
        case Type::exponential_ptt:
        case Type::giesekus:
          return A - identity;
      }
    return SymmetricMatrix2();
  }



  SymmetricMatrix2
  ConstitutiveModel::relaxation_function(const SymmetricMatrix2 &A) const
  {
    switch (model_type)
      {
        case Type::newtonian:
          return SymmetricMatrix2();
        case Type::oldroyd_b:
          return A - identity;
        case Type::fene_p:
          return fene_factor(A, L2_value, "FENE-P") * A - identity;
        case Type::fene_cr:
          return fene_factor(A, L2_value, "FENE-CR") * (A - identity);
        case Type::linear_ptt:
          return (1.0 + epsilon_value * (dealii::trace(A) - 2.0)) * (A - identity);
        case Type::exponential_ptt:
          return std::exp(epsilon_value * (dealii::trace(A) - 2.0)) * (A - identity);
        case Type::giesekus:
          {
            // A^2 of a symmetric 2x2 matrix, written out (symmetric by construction)
            SymmetricMatrix2 A2;
            A2[0][0] = A[0][0] * A[0][0] + A[0][1] * A[0][1];
            A2[1][1] = A[1][1] * A[1][1] + A[0][1] * A[0][1];
            A2[0][1] = A[0][1] * (A[0][0] + A[1][1]);
            return alpha_value * A2 + (1.0 - 2.0 * alpha_value) * A - (1.0 - alpha_value) * identity;
          }
      }
    return SymmetricMatrix2();
  }



  SymmetricMatrix2
  ConstitutiveModel::rest_state() const
  {
    if (model_type == Type::fene_p)
      return (L2_value / (L2_value + 2.0)) * identity;
    return identity;
  }



  const Selection<ConstitutiveModel::Type> ConstitutiveModel::type_names{
    {"newtonian", Type::newtonian}, {"oldroyd b", Type::oldroyd_b},   {"fene-p", Type::fene_p},
    {"fene-cr", Type::fene_cr},     {"linear ptt", Type::linear_ptt}, {"exponential ptt", Type::exponential_ptt},
    {"giesekus", Type::giesekus}};



  void
  ConstitutiveModel::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Physics");
    {
      prm.declare_entry("Constitutive model", "newtonian", Patterns::Selection(type_names.pattern()),
                        "Constitutive model (VEISPH description, Table I). A Newtonian scene uses the total "
                        "viscosity 1/Re and stores no conformation tensor.");
      prm.declare_entry("FENE L2", "100", Patterns::Double(0),
                        "Extensibility L^2 of FENE-P and FENE-CR; must be > 2 (tr A = 2 at rest in 2D).");
      prm.declare_entry("PTT epsilon", "0.25", Patterns::Double(0), "Nonlinearity epsilon >= 0 of the PTT models.");
      prm.declare_entry("Giesekus alpha", "0.1", Patterns::Double(0, 0.5),
                        "Mobility alpha of Giesekus, 0 < alpha <= 0.5.");
    }
    prm.leave_subsection();
  }



  ConstitutiveModel
  ConstitutiveModel::parse_parameters(ParameterHandler &prm, const std::string &source)
  {
    prm.enter_subsection("Physics");
    const Type   type    = type_names.parse(prm.get("Constitutive model"));
    const double L2      = prm.get_double("FENE L2");
    const double epsilon = prm.get_double("PTT epsilon");
    const double alpha   = prm.get_double("Giesekus alpha");
    prm.leave_subsection();
    if ((type == Type::fene_p || type == Type::fene_cr) && !(L2 > 2))
      input_error(source, "Physics", "FENE L2", "must be > 2 (tr A = 2 at rest), got " + std::to_string(L2));
    if (type == Type::giesekus && !(alpha > 0))
      input_error(source, "Physics", "Giesekus alpha", "must satisfy 0 < alpha <= 0.5");
    return ConstitutiveModel(type, L2, epsilon, alpha);
  }
} // namespace veisph
