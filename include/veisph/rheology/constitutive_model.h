// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_rheology_constitutive_model_h
#define veisph_rheology_constitutive_model_h

#include <deal.II/base/symmetric_tensor.h>

#include <veisph/core/selection.h>
#include <veisph/core/types.h>

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /** A symmetric 2x2 matrix: the conformation tensor A, its logarithm Psi, the polymer stress. */
  using SymmetricMatrix2 = dealii::SymmetricTensor<2, dim>;

  /**
   * The constitutive models of Table I of the VEISPH description: the strain
   * function f_S, which gives the polymer stress tau_p = f_S(A) (in units of
   * eta_p/lambda), and the relaxation function f_R of the conformation
   * equation
   *   dA/dt - (grad u) A - A (grad u)^T = -(1/Wi) f_R(A).
   *
   * With T = tr A, D = A - I and the 2D rest trace tr I = 2:
   *
   * | model           | f_S(A)              | f_R(A)                                  |
   * |-----------------|---------------------|-----------------------------------------|
   * | Newtonian       | 0                   | 0 (no conformation is evolved)          |
   * | Oldroyd-B       | D                   | D                                       |
   * | FENE-P          | A/(1 - T/L^2) - I   | A/(1 - T/L^2) - I                       |
   * | FENE-CR         | D/(1 - T/L^2)       | D/(1 - T/L^2)                           |
   * | linear PTT      | D                   | [1 + epsilon tr D] D                    |
   * | exponential PTT | D                   | exp(epsilon tr D) D                     |
   * | Giesekus        | D                   | alpha A^2 + (1 - 2 alpha) A - (1 - alpha) I |
   *
   * Convention (FENE-P): Table I is used literally in 2D, so the rest state
   * is not I but A_eq = I/(1 + 2/L^2) = L^2/(L^2 + 2) I (f_R(A_eq) = 0), and
   * the zero-shear polymer viscosity is eta_p L^2/(L^2 + 2), not eta_p. Many
   * other codes use the 3D form (L^2 - 3)/(L^2 - tr A) instead.
   *
   * The FENE functions require tr A < L^2; they throw (ExcMessage naming the
   * model, tr A and L^2) otherwise.
   */
  class ConstitutiveModel
  {
  public:
    /** The available models (Table I; `newtonian` has no polymer stress). */
    enum class Type
    {
      newtonian,
      oldroyd_b,
      fene_p,
      fene_cr,
      linear_ptt,
      exponential_ptt,
      giesekus
    };

    /**
     * Create a model. Only the parameters of the chosen model are used and
     * checked (AssertThrow, the message names the allowed range):
     * @param[in] type the model.
     * @param[in] L2 maximum extensibility L^2 of the FENE models; L^2 > 2
     *   (the 2D rest trace) is required.
     * @param[in] epsilon the PTT parameter; epsilon >= 0. (The relaxation
     *   keeps A positive definite for epsilon <= 1/2; above that the linear
     *   PTT model itself can lose positive definiteness in compression.)
     * @param[in] alpha the Giesekus mobility; 0 < alpha <= 1/2.
     */
    explicit ConstitutiveModel(const Type type = Type::newtonian, const double L2 = 100.0, const double epsilon = 0.25,
                               const double alpha = 0.1);

    /** The model type. */
    Type
    type() const
    {
      return model_type;
    }

    /** L^2 (FENE models). */
    double
    L2() const
    {
      return L2_value;
    }

    /** epsilon (PTT models). */
    double
    epsilon() const
    {
      return epsilon_value;
    }

    /** alpha (Giesekus). */
    double
    alpha() const
    {
      return alpha_value;
    }

    /** True for every model but the Newtonian one. */
    bool
    is_viscoelastic() const
    {
      return model_type != Type::newtonian;
    }

    /**
     * The strain function: tau_p = f_S(A) (Table I, see the class
     * documentation). Zero for the Newtonian model.
     */
    SymmetricMatrix2
    strain_function(const SymmetricMatrix2 &A) const;

    /**
     * The relaxation function f_R(A) of dA/dt = ... - (1/Wi) f_R(A) (Table I,
     * see the class documentation). Zero for the Newtonian model.
     */
    SymmetricMatrix2
    relaxation_function(const SymmetricMatrix2 &A) const;

    /**
     * The equilibrium conformation, f_R(A_eq) = 0: A_eq = I for every model
     * except FENE-P, for which A_eq = I/(1 + 2/L^2) (Table I taken literally
     * in 2D). The initial log-conformation is Psi = log(A_eq).
     */
    SymmetricMatrix2
    rest_state() const;

    /**
     * The model names of the case file: "newtonian", "oldroyd b", "fene-p",
     * "fene-cr", "linear ptt", "exponential ptt", "giesekus".
     */
    static const Selection<Type> type_names;

    /** The name of @p type in the case file. */
    static const std::string &
    name(const Type type)
    {
      return type_names.name(type);
    }

    /**
     * Declare the model's entries of subsection Physics: 'Constitutive
     * model' and the parameters of the models ('FENE L2', 'PTT epsilon',
     * 'Giesekus alpha'). A new model declares its parameters here.
     */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /**
     * Read the entries of declare_parameters(), check the chosen model's
     * parameters (input_error() naming the entry; @p source names the
     * input) and return the model.
     */
    static ConstitutiveModel
    parse_parameters(dealii::ParameterHandler &prm, const std::string &source);

  private:
    Type   model_type;
    double L2_value;
    double epsilon_value;
    double alpha_value;
  };
} // namespace veisph

#endif
