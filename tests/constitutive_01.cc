// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors
//
// Checks the constitutive models (Table I, written out again here independently), their limits, names and
// parameter checks, and their rest states. (The conformation updates: conformation_01.)

#include "constitutive_common.h"

namespace
{
  void
  test_table()
  {
    std::cout << "* Table I at A = [[2.5, 0.7], [0.7, 1.3]] (components printed as [xx, xy, yy])" << std::endl;
    const Sym a = {2.5, 0.7, 1.3};
    for (const ModelCase &m : table_models)
      {
        const ConstitutiveModel model = make(m);
        const Sym               fs    = to_sym(model.strain_function(to_tensor(a)));
        const Sym               fr    = to_sym(model.relaxation_function(to_tensor(a)));
        const double            err =
          std::max(max_abs_difference(fs, table_strain(m, a)), max_abs_difference(fr, table_relaxation(m, a)));
        std::cout << describe(m) << ": f_S = " << print(fs) << ", f_R = " << print(fr) << "; against Table I "
                  << verdict(err, 1e-13) << " (max deviation " << sci(err) << ")" << std::endl;
      }

    std::cout << "* Limits: FENE with L^2 = 1e8, PTT with epsilon = 0, Giesekus with alpha = 1e-8 against Oldroyd-B"
              << std::endl;
    const Sym oldroyd_fs = table_strain({Type::oldroyd_b, 0, 0, 0}, a);
    const Sym oldroyd_fr = table_relaxation({Type::oldroyd_b, 0, 0, 0}, a);
    // deviation / small parameter -> its first-order coefficient: FENE-P tr A max|A| = 9.5, FENE-CR tr A
    // max|A - I| = 5.7, Giesekus max|(A - I)^2| = 2.74, PTT 0
    const std::vector<std::pair<ModelCase, double>> limits = {{{Type::fene_p, 1e8, 0, 0}, 1e-8},
                                                              {{Type::fene_cr, 1e8, 0, 0}, 1e-8},
                                                              {{Type::linear_ptt, 0, 0, 0}, 1.0},
                                                              {{Type::exponential_ptt, 0, 0, 0}, 1.0},
                                                              {{Type::giesekus, 0, 0, 1e-8}, 1e-8}};
    for (const auto &[m, small] : limits)
      {
        const ConstitutiveModel model = make(m);
        const double err = std::max(max_abs_difference(to_sym(model.strain_function(to_tensor(a))), oldroyd_fs),
                                    max_abs_difference(to_sym(model.relaxation_function(to_tensor(a))), oldroyd_fr));
        std::cout << describe(m) << ": max |f - f_Oldroyd-B| = " << sci(err) << " " << verdict(err, 1e-6);
        if (small < 1)
          std::cout << ", deviation / " << (m.type == Type::giesekus ? "alpha" : "L^-2") << " = "
                    << fix(err / small, 4);
        std::cout << std::endl;
      }
  }



  void
  test_names_and_parameters()
  {
    std::cout << "* Names and parameter checks" << std::endl;
    std::string       names = ConstitutiveModel::type_names.pattern();
    std::stringstream list(names);
    std::string       name;
    bool              round_trip = true;
    unsigned int      n          = 0;
    while (std::getline(list, name, '|'))
      {
        round_trip = round_trip && ConstitutiveModel::name(ConstitutiveModel::type_names.parse(name)) == name;
        ++n;
      }
    std::cout << "type_names.pattern() = " << names << ": " << n << " names, parse/name round trip "
              << verdict(round_trip && n == 7) << std::endl;
    std::cout << "type_names.parse(\"oldroyd-b\") throws naming the allowed values: "
              << verdict(throws_with([] { ConstitutiveModel::type_names.parse("oldroyd-b"); }, "allowed: " + names))
              << std::endl;

    const std::vector<std::tuple<std::string, ModelCase, std::string>> bad = {
      {"fene-p, L^2 = 2", {Type::fene_p, 2, 0, 0}, "L^2 > 2"},
      {"fene-cr, L^2 = 1", {Type::fene_cr, 1, 0, 0}, "L^2 > 2"},
      {"linear ptt, epsilon = -0.1", {Type::linear_ptt, 0, -0.1, 0}, "epsilon >= 0"},
      {"exponential ptt, epsilon = -0.1", {Type::exponential_ptt, 0, -0.1, 0}, "epsilon >= 0"},
      {"giesekus, alpha = 0", {Type::giesekus, 0, 0, 0}, "0 < alpha <= 0.5"},
      {"giesekus, alpha = 0.6", {Type::giesekus, 0, 0, 0.6}, "0 < alpha <= 0.5"}};
    for (const auto &[what, m, needle] : bad)
      std::cout << what << " throws naming '" << needle << "': " << verdict(throws_with([&] { make(m); }, needle))
                << std::endl;
    const std::vector<std::pair<std::string, ModelCase>> good = {
      {"giesekus, alpha = 0.5", {Type::giesekus, 0, 0, 0.5}},
      {"linear ptt, epsilon = 0", {Type::linear_ptt, 0, 0, 0}},
      {"oldroyd b, L^2 = epsilon = alpha = 0", {Type::oldroyd_b, 0, 0, 0}}};
    for (const auto &[what, m] : good)
      std::cout << what << " accepted: " << verdict(!throws_with([&] { make(m); }, "")) << std::endl;
    std::cout << "oldroyd b update with Wi = 0 throws naming 'Wi > 0': "
              << verdict(throws_with(
                   [] {
                     SymmetricMatrix2 Psi;
                     conformation::advance_log_conformation(Psi, Matrix2(), make({Type::oldroyd_b, 0, 0, 0}), 0.0, 0.1);
                   },
                   "Wi > 0"))
              << "; newtonian update with Wi = 0 ignores Wi: "
              << verdict(!throws_with(
                   [] {
                     SymmetricMatrix2 A;
                     conformation::advance_conformation(A, Matrix2(), make({Type::newtonian, 0, 0, 0}), 0.0, 0.1);
                   },
                   ""))
              << std::endl;
    std::cout << "fene-p (L^2 = 20) at tr A = 20 throws naming 'tr A': "
              << verdict(throws_with(
                   [] {
                     make({Type::fene_p, 20, 0, 0}).strain_function(to_tensor({10, 0, 10}));
                   },
                   "tr A"))
              << std::endl;
  }



  void
  test_rest_states()
  {
    std::cout << "* Rest states: f_R(A_eq) = 0; a log-conformation step without flow and one of pure rotation "
                 "(grad u = [[0, -1], [1, 0]]) keep Psi = log A_eq"
              << std::endl;
    const Matrix2 rotation = matrix(0, -1, 1, 0);
    for (const ModelCase &m : table_models)
      {
        const ConstitutiveModel model = make(m);
        const SymmetricMatrix2  A_eq  = model.rest_state();
        const double            fr    = max_abs(to_sym(model.relaxation_function(A_eq)));
        const double            fr_t  = max_abs(table_relaxation(m, to_sym(A_eq)));
        const SymmetricMatrix2  Psi0  = conformation::log(A_eq);
        SymmetricMatrix2        Psi1  = Psi0;
        conformation::advance_log_conformation(Psi1, Matrix2(), model, 1.0, 0.1);
        SymmetricMatrix2 Psi2 = Psi0;
        conformation::advance_log_conformation(Psi2, rotation, model, 1.0, 0.1);
        SymmetricMatrix2 A3 = A_eq;
        conformation::advance_conformation(A3, rotation, model, 1.0, 0.1);
        const double drift =
          std::max({max_abs_difference(to_sym(Psi1), to_sym(Psi0)), max_abs_difference(to_sym(Psi2), to_sym(Psi0)),
                    max_abs_difference(to_sym(A3), to_sym(A_eq))});
        std::cout << describe(m) << ": A_eq = " << print(to_sym(A_eq)) << ", |f_R(A_eq)| = " << sci(fr) << " (Table I "
                  << sci(fr_t) << ") " << verdict(std::max(fr, fr_t), 1e-14) << ", max change of Psi and A "
                  << sci(drift) << " " << verdict(drift, 1e-14) << std::endl;
      }
  }
} // namespace



int
main()
{
  test_table();
  test_names_and_parameters();
  test_rest_states();
  return 0;
}
