// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors
//
// Checks the constitutive models (Table I, written out again here independently), their limits, names and
// parameter checks; the 2x2 eigen-decomposition and matrix log/exp; the Fattal-Kupferman log-conformation rate
// against the derivative of log A; the log-conformation and plain conformation updates: rest states, pure rotation,
// relaxation against an RK4 reference, robustness to stiff steps and over-stretched FENE states, and simple-shear
// steady states (Oldroyd-B analytic; the other models against the steady equations).

#include <veisph/rheology/conformation.h>
#include <veisph/rheology/constitutive_model.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

using namespace veisph;

namespace
{
  using Type = ConstitutiveModel::Type;

  std::string
  sci(const double x, const int digits = 1)
  {
    std::ostringstream s;
    s << std::scientific << std::setprecision(digits) << x;
    return s.str();
  }

  std::string
  fix(const double x, const int digits = 6)
  {
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << x;
    return s.str();
  }

  /** "ok" if err < tol (and err is a number), else FAILED with the measured value. */
  std::string
  verdict(const double err, const double tol)
  {
    if (err < tol)
      return "ok";
    return "FAILED (" + sci(err, 2) + ")";
  }

  std::string
  verdict(const bool good)
  {
    return good ? "ok" : "FAILED";
  }

  /** The test's own symmetric 2x2 matrix, independent of deal.II's tensors. */
  struct Sym
  {
    double xx, xy, yy;
  };

  Sym
  to_sym(const SymmetricMatrix2 &A)
  {
    return {A[0][0], A[0][1], A[1][1]};
  }

  SymmetricMatrix2
  to_tensor(const Sym &a)
  {
    SymmetricMatrix2 A;
    A[0][0] = a.xx;
    A[0][1] = a.xy;
    A[1][1] = a.yy;
    return A;
  }

  double
  max_abs_difference(const Sym &a, const Sym &b)
  {
    return std::max({std::abs(a.xx - b.xx), std::abs(a.xy - b.xy), std::abs(a.yy - b.yy)});
  }

  double
  max_abs(const Sym &a)
  {
    return std::max({std::abs(a.xx), std::abs(a.xy), std::abs(a.yy)});
  }

  std::string
  print(const Sym &a, const int digits = 6)
  {
    return "[" + fix(a.xx, digits) + ", " + fix(a.xy, digits) + ", " + fix(a.yy, digits) + "]";
  }

  /** Parameters of one model for this test. */
  struct ModelCase
  {
    Type   type;
    double L2, epsilon, alpha;
  };

  /** Table I of the VEISPH description, written out component by component. */
  Sym
  table_strain(const ModelCase &m, const Sym &a)
  {
    const double T = a.xx + a.yy;
    switch (m.type)
      {
        case Type::newtonian:
          return {0, 0, 0};
        case Type::fene_p:
          {
            const double f = 1.0 / (1.0 - T / m.L2);
            return {f * a.xx - 1.0, f * a.xy, f * a.yy - 1.0};
          }
        case Type::fene_cr:
          {
            const double f = 1.0 / (1.0 - T / m.L2);
            return {f * (a.xx - 1.0), f * a.xy, f * (a.yy - 1.0)};
          }
        default:
          return {a.xx - 1.0, a.xy, a.yy - 1.0};
      }
  }

  Sym
  table_relaxation(const ModelCase &m, const Sym &a)
  {
    const double T = a.xx + a.yy;
    switch (m.type)
      {
        case Type::newtonian:
          return {0, 0, 0};
        case Type::oldroyd_b:
          return {a.xx - 1.0, a.xy, a.yy - 1.0};
        case Type::fene_p:
        case Type::fene_cr:
          return table_strain(m, a);
        case Type::linear_ptt:
          {
            const double f = 1.0 + m.epsilon * (T - 2.0);
            return {f * (a.xx - 1.0), f * a.xy, f * (a.yy - 1.0)};
          }
        case Type::exponential_ptt:
          {
            const double f = std::exp(m.epsilon * (T - 2.0));
            return {f * (a.xx - 1.0), f * a.xy, f * (a.yy - 1.0)};
          }
        case Type::giesekus:
          {
            const double al = m.alpha;
            // A^2 = [[xx^2 + xy^2, xy (xx + yy)], [., yy^2 + xy^2]]
            return {al * (a.xx * a.xx + a.xy * a.xy) + (1 - 2 * al) * a.xx - (1 - al),
                    al * a.xy * (a.xx + a.yy) + (1 - 2 * al) * a.xy,
                    al * (a.yy * a.yy + a.xy * a.xy) + (1 - 2 * al) * a.yy - (1 - al)};
          }
      }
    return {0, 0, 0};
  }

  /** L A + A L^T for L = [[l00, l01], [l10, l11]]. */
  Sym
  upper_convected(const Matrix2 &L, const Sym &a)
  {
    return {2 * (L[0][0] * a.xx + L[0][1] * a.xy), L[0][0] * a.xy + L[0][1] * a.yy + L[1][0] * a.xx + L[1][1] * a.xy,
            2 * (L[1][0] * a.xy + L[1][1] * a.yy)};
  }

  ConstitutiveModel
  make(const ModelCase &m)
  {
    return ConstitutiveModel(m.type, m.L2, m.epsilon, m.alpha);
  }

  std::string
  describe(const ModelCase &m)
  {
    std::string s = ConstitutiveModel::name(m.type);
    if (m.type == Type::fene_p || m.type == Type::fene_cr)
      s += " (L^2 = " + (m.L2 >= 1e4 ? sci(m.L2, 0) : fix(m.L2, 0)) + ")";
    if (m.type == Type::linear_ptt || m.type == Type::exponential_ptt)
      s += " (epsilon = " + (m.epsilon > 0 && m.epsilon < 1e-3 ? sci(m.epsilon, 0) : fix(m.epsilon, 2)) + ")";
    if (m.type == Type::giesekus)
      s += " (alpha = " + (m.alpha < 1e-3 ? sci(m.alpha, 0) : fix(m.alpha, 2)) + ")";
    return s;
  }

  Matrix2
  matrix(const double a00, const double a01, const double a10, const double a11)
  {
    Matrix2 L;
    L[0][0] = a00;
    L[0][1] = a01;
    L[1][0] = a10;
    L[1][1] = a11;
    return L;
  }

  /** R(theta) diag(l0, l1) R(theta)^T. */
  Sym
  rotated(const double l0, const double l1, const double theta)
  {
    const double c = std::cos(theta), s = std::sin(theta);
    return {l0 * c * c + l1 * s * s, (l0 - l1) * c * s, l0 * s * s + l1 * c * c};
  }

  bool
  throws_with(const std::function<void()> &f, const std::string &needle)
  {
    try
      {
        f();
      }
    catch (const std::exception &e)
      {
        // deal.II breaks the message into lines: compare with whitespace runs collapsed to one space
        std::string message;
        for (const char c : std::string(e.what()))
          if (!std::isspace(static_cast<unsigned char>(c)))
            message += c;
          else if (!message.empty() && message.back() != ' ')
            message += ' ';
        return message.find(needle) != std::string::npos;
      }
    return false;
  }

  const std::vector<ModelCase> table_models = {{Type::newtonian, 0, 0, 0},        {Type::oldroyd_b, 0, 0, 0},
                                               {Type::fene_p, 20, 0, 0},          {Type::fene_cr, 20, 0, 0},
                                               {Type::linear_ptt, 0, 0.25, 0},    {Type::exponential_ptt, 0, 0.25, 0},
                                               {Type::giesekus, 0, 0, 0.2}};

  const std::vector<ModelCase> viscoelastic_models = {{Type::oldroyd_b, 0, 0, 0},       {Type::fene_p, 50, 0, 0},
                                                      {Type::fene_cr, 50, 0, 0},        {Type::linear_ptt, 0, 0.25, 0},
                                                      {Type::exponential_ptt, 0, 0.25, 0}, {Type::giesekus, 0, 0, 0.2}};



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
        const double            err   = std::max(max_abs_difference(fs, table_strain(m, a)),
                                      max_abs_difference(fr, table_relaxation(m, a)));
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
          std::cout << ", deviation / " << (m.type == Type::giesekus ? "alpha" : "L^-2") << " = " << fix(err / small, 4);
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
    const std::vector<std::pair<std::string, ModelCase>> good = {{"giesekus, alpha = 0.5", {Type::giesekus, 0, 0, 0.5}},
                                                                 {"linear ptt, epsilon = 0", {Type::linear_ptt, 0, 0, 0}},
                                                                 {"oldroyd b, L^2 = epsilon = alpha = 0",
                                                                  {Type::oldroyd_b, 0, 0, 0}}};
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
              << verdict(throws_with([] { make({Type::fene_p, 20, 0, 0}).strain_function(to_tensor({10, 0, 10})); },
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
        const double drift = std::max({max_abs_difference(to_sym(Psi1), to_sym(Psi0)),
                                       max_abs_difference(to_sym(Psi2), to_sym(Psi0)),
                                       max_abs_difference(to_sym(A3), to_sym(A_eq))});
        std::cout << describe(m) << ": A_eq = " << print(to_sym(A_eq)) << ", |f_R(A_eq)| = " << sci(fr) << " (Table I "
                  << sci(fr_t) << ") " << verdict(std::max(fr, fr_t), 1e-14) << ", max change of Psi and A "
                  << sci(drift) << " " << verdict(drift, 1e-14) << std::endl;
      }
  }



  void
  test_eigen_log_exp()
  {
    std::cout << "* Eigen-decomposition, log and exp" << std::endl;
    struct Case
    {
      std::string name;
      Sym         a;
    };
    const std::vector<Case> cases = {{"[[2.5, 0.7], [0.7, 1.3]]", {2.5, 0.7, 1.3}},
                                     {"identity", {1, 0, 1}},
                                     {"4 I", {4, 0, 4}},
                                     {"diag(1e-3, 5)", {1e-3, 0, 5}},
                                     {"eigenvalues 1e6, 1e-2 at 0.3 rad", rotated(1e6, 1e-2, 0.3)},
                                     {"eigenvalues 1 + 1e-9, 1 at 1 rad", rotated(1 + 1e-9, 1, 1.0)},
                                     {"eigenvalues 2, 2 (1 + 1e-14) at -0.7 rad", rotated(2, 2 * (1 + 1e-14), -0.7)},
                                     {"[[1, 1e-13], [1e-13, 1]]", {1, 1e-13, 1}},
                                     {"[[3, 0.2], [0.2, 3 - 1e-12]]", {3, 0.2, 3 - 1e-12}}};
    for (const Case &c : cases)
      {
        const Sym              a = c.a;
        const SymmetricMatrix2 A = to_tensor(a);
        double                 lambda[2];
        Vector2                v[2];
        conformation::eigen_decomposition(A, lambda, v);
        double residual = 0, orthonormality = 0;
        for (unsigned int k = 0; k < 2; ++k)
          {
            const Vector2 Av = Vector2({a.xx * v[k][0] + a.xy * v[k][1], a.xy * v[k][0] + a.yy * v[k][1]});
            residual         = std::max(residual, (Av - lambda[k] * v[k]).norm() / max_abs(a));
            orthonormality   = std::max(orthonormality, std::abs(v[k].norm() - 1));
          }
        orthonormality            = std::max(orthonormality, std::abs(v[0] * v[1]));
        const bool   rotation     = std::abs(cross(v[0], v[1]) - 1) < 1e-15;
        const bool   ordered      = lambda[0] >= lambda[1];
        const double trace_error  = std::abs(lambda[0] + lambda[1] - (a.xx + a.yy)) / max_abs(a);
        const Sym    back         = to_sym(conformation::exp(conformation::log(A)));
        const double round_trip   = max_abs_difference(back, a) / max_abs(a);
        const Sym    Psi          = to_sym(conformation::log(A));
        const double log_trace    = std::abs(Psi.xx + Psi.yy - std::log(lambda[0] * lambda[1]));
        const bool   min_ev_agree = conformation::min_eigenvalue(A) == lambda[1];
        std::cout << c.name << ": lambda = " << sci(lambda[0], 6) << ", " << sci(lambda[1], 6)
                  << "; A v = lambda v " << verdict(std::max(residual, trace_error), 1e-14) << " ("
                  << sci(std::max(residual, trace_error)) << "), orthonormal rotation "
                  << verdict(orthonormality < 1e-15 && rotation) << ", ordered " << verdict(ordered)
                  << ", min_eigenvalue " << verdict(min_ev_agree) << "; |exp(log A) - A|/|A| = " << sci(round_trip)
                  << " " << verdict(round_trip, 1e-12) << ", tr log A = ln det A " << verdict(log_trace, 1e-12)
                  << std::endl;
      }
    {
      double  lambda[2];
      Vector2 v[2];
      conformation::eigen_decomposition(to_tensor({3, 0, 3}), lambda, v);
      std::cout << "3 I: identity basis returned "
                << verdict(v[0][0] == 1 && v[0][1] == 0 && v[1][0] == 0 && v[1][1] == 1 && lambda[0] == 3 &&
                           lambda[1] == 3)
                << std::endl;
      conformation::eigen_decomposition(to_tensor({1, 0, 4}), lambda, v);
      std::cout << "diag(1, 4): ordered lambda = " << fix(lambda[0], 1) << ", " << fix(lambda[1], 1)
                << ", v_0 = (" << fix(v[0][0], 1) << ", " << fix(v[0][1], 1) << ") "
                << verdict(lambda[0] == 4 && lambda[1] == 1 && std::abs(v[0][1]) == 1) << std::endl;
      // log of a known diagonal matrix, and of a rotated one: R diag(1, 2) R^T
      const Sym    known = to_sym(conformation::log(to_tensor(rotated(std::exp(1.0), std::exp(2.0), 0.4))));
      const double err   = max_abs_difference(known, rotated(1, 2, 0.4));
      std::cout << "log(R diag(e, e^2) R^T) = R diag(1, 2) R^T " << verdict(err, 1e-14) << " (" << sci(err) << ")"
                << std::endl;
      const Sym    Psi  = {0.8, -0.3, -1.1};
      const double err2 = max_abs_difference(to_sym(conformation::log(conformation::exp(to_tensor(Psi)))), Psi);
      std::cout << "log(exp(Psi)) = Psi for Psi = [[0.8, -0.3], [-0.3, -1.1]] " << verdict(err2, 1e-14) << " ("
                << sci(err2) << ")" << std::endl;
      std::cout << "log([[1, 2], [2, 1]]) (indefinite) throws naming 'not positive definite': "
                << verdict(throws_with([] { conformation::log(to_tensor({1, 2, 1})); }, "not positive definite"))
                << std::endl;
      std::cout << "min_eigenvalue([[1, 2], [2, 1]]) = " << fix(conformation::min_eigenvalue(to_tensor({1, 2, 1})), 6)
                << " " << verdict(std::abs(conformation::min_eigenvalue(to_tensor({1, 2, 1})) + 1) < 1e-15)
                << std::endl;
    }
  }



  void
  test_log_rate()
  {
    std::cout << "* Log-conformation rate Omega Psi - Psi Omega + 2B against d/dt log A along dA/dt = L A + A L^T"
              << std::endl;
    const Matrix2 L = matrix(0.3, 1.1, -0.4, -0.3);
    const std::vector<std::pair<std::string, Sym>> cases = {{"[[2.5, 0.7], [0.7, 1.3]]", {2.5, 0.7, 1.3}},
                                                            {"eigenvalues 50, 0.05 at 2 rad", rotated(50, 0.05, 2.0)},
                                                            {"eigenvalues 1 + 1e-7, 1 at 0.5 rad", rotated(1 + 1e-7, 1, 0.5)},
                                                            {"identity", {1, 0, 1}}};
    for (const auto &[name, a] : cases)
      {
        const SymmetricMatrix2 A    = to_tensor(a);
        const Sym              E    = upper_convected(L, a);
        const double           step = 1e-5 * std::min(1.0, conformation::min_eigenvalue(A));
        const Sym              plus = to_sym(conformation::log(A + step * to_tensor(E)));
        const Sym              minus = to_sym(conformation::log(A - step * to_tensor(E)));
        const Sym              fd    = {(plus.xx - minus.xx) / (2 * step), (plus.xy - minus.xy) / (2 * step),
                                (plus.yy - minus.yy) / (2 * step)};
        const Sym              rate  = to_sym(conformation::log_conformation_rate(conformation::log(A), L));
        const double           err   = max_abs_difference(rate, fd) / max_abs(fd);
        std::cout << "A = " << name << ": rate = " << print(rate, 5) << ", relative deviation from the "
                  << "central difference " << sci(err) << " " << verdict(err, 1e-6) << std::endl;
      }
    const Sym    rate_rest = to_sym(conformation::log_conformation_rate(SymmetricMatrix2(), L));
    const double err       = max_abs_difference(rate_rest, {2 * L[0][0], L[0][1] + L[1][0], 2 * L[1][1]});
    std::cout << "Psi = 0: rate = L + L^T " << verdict(err, 1e-15) << " (" << sci(err) << ")" << std::endl;
    const Sym    rate_near = to_sym(conformation::log_conformation_rate(to_tensor({1e-12, 0, -1e-12}), L));
    const double err_near  = max_abs_difference(rate_near, rate_rest);
    std::cout << "Psi = diag(1e-12, -1e-12): rate continuous at coincidence " << verdict(err_near, 1e-11) << " ("
              << sci(err_near) << ")" << std::endl;
  }



  /** RK4 reference of dA/dt = -(1/Wi) f_R(A) (Table I of this test) over dt in n sub-steps. */
  Sym
  relax_reference(const ModelCase &m, const Sym &a0, const double Wi, const double dt, const unsigned int n)
  {
    const double h   = dt / n;
    Sym          a   = a0;
    const auto   rhs = [&](const Sym &x) {
      const Sym f = table_relaxation(m, x);
      return Sym{-f.xx / Wi, -f.xy / Wi, -f.yy / Wi};
    };
    const auto axpy = [](const Sym &x, const double s, const Sym &y) {
      return Sym{x.xx + s * y.xx, x.xy + s * y.xy, x.yy + s * y.yy};
    };
    for (unsigned int i = 0; i < n; ++i)
      {
        const Sym k1 = rhs(a);
        const Sym k2 = rhs(axpy(a, h / 2, k1));
        const Sym k3 = rhs(axpy(a, h / 2, k2));
        const Sym k4 = rhs(axpy(a, h, k3));
        a.xx += h / 6 * (k1.xx + 2 * k2.xx + 2 * k3.xx + k4.xx);
        a.xy += h / 6 * (k1.xy + 2 * k2.xy + 2 * k3.xy + k4.xy);
        a.yy += h / 6 * (k1.yy + 2 * k2.yy + 2 * k3.yy + k4.yy);
      }
    return a;
  }



  void
  test_relaxation()
  {
    std::cout << "* Relaxation step (grad u = 0, Wi = 1) against RK4 (20000 sub-steps) of dA/dt = -f_R(A)" << std::endl;
    const double                 Wi     = 1.0;
    std::vector<ModelCase>       models = viscoelastic_models;
    models.push_back({Type::linear_ptt, 0, 1e-6, 0});
    models.push_back({Type::exponential_ptt, 0, 1e-6, 0});
    const std::vector<std::pair<std::string, Sym>> starts = {{"stretched A = [[6, 2], [2, 1.5]]", {6, 2, 1.5}},
                                                             {"compressed A = [[0.5, 0.1], [0.1, 0.3]]", {0.5, 0.1, 0.3}}};
    for (const auto &[start, a0] : starts)
      {
        std::cout << start << ":" << std::endl;
        for (const ModelCase &m : models)
          {
            const ConstitutiveModel model = make(m);
            // exact schemes: any step; backward Euler: local error O(dt^2), checked in the asymptotic range
            const bool exact = !(m.type == Type::fene_p || m.type == Type::fene_cr);
            const double dts[2] = {exact ? 1.0 : 0.01, exact ? 0.1 : 0.005};
            double       err[2];
            for (unsigned int i = 0; i < 2; ++i)
              {
                SymmetricMatrix2 Psi = conformation::log(to_tensor(a0));
                conformation::advance_log_conformation(Psi, Matrix2(), model, Wi, dts[i]);
                const Sym reference = relax_reference(m, a0, Wi, dts[i], 20000);
                err[i] = max_abs_difference(to_sym(conformation::exp(Psi)), reference) / max_abs(reference);
              }
            std::cout << "  " << describe(m) << (exact ? " (exact)" : " (backward Euler)") << ": relative error dt = "
                      << fix(dts[0], 3)
                      << " " << sci(err[0]) << " " << verdict(err[0], exact ? 1e-12 : 1e-3) << ", dt = "
                      << fix(dts[1], 3) << " " << sci(err[1]) << " " << verdict(err[1], exact ? 1e-12 : 3e-4);
            if (!exact)
              std::cout << ", ratio " << fix(err[0] / err[1], 1) << " (local error O(dt^2)) "
                        << verdict(err[0] / err[1] > 3.5 && err[0] / err[1] < 4.5);
            std::cout << std::endl;
          }
      }
  }



  void
  test_stiff_steps()
  {
    std::cout << "* Stiff and over-stretching steps keep A symmetric positive definite (and tr A < L^2 for FENE)"
              << std::endl;
    struct Step
    {
      std::string name;
      Sym         Psi;
      Matrix2     grad_u;
      double      dt;
    };
    const std::vector<Step> steps = {
      {"relaxation from eigenvalues 1e4, 1e-3, dt = 10 Wi", to_sym(conformation::log(to_tensor(rotated(1e4, 1e-3, 0.6)))),
       Matrix2(), 10.0},
      {"extension grad u = diag(5, -5) from rest, dt = Wi", {0, 0, 0}, matrix(5, 0, 0, -5), 1.0},
      {"shear grad u = [[0, 30], [0, 0]] from eigenvalues 40, 0.1, dt = 0.2 Wi",
       to_sym(conformation::log(to_tensor(rotated(40, 0.1, 0.3)))), matrix(0, 30, 0, 0), 0.2}};
    for (const Step &s : steps)
      {
        std::cout << s.name << ":";
        for (const ModelCase &m : viscoelastic_models)
          {
            const ConstitutiveModel model = make(m);
            SymmetricMatrix2        Psi   = to_tensor(s.Psi);
            conformation::advance_log_conformation(Psi, s.grad_u, model, 1.0, s.dt);
            const SymmetricMatrix2 A      = conformation::exp(Psi);
            const double           T      = dealii::trace(A);
            const bool             finite = std::isfinite(Psi[0][0]) && std::isfinite(Psi[0][1]) && std::isfinite(Psi[1][1]);
            const bool             spd    = finite && conformation::min_eigenvalue(A) > 0;
            const bool bounded = (m.type == Type::fene_p || m.type == Type::fene_cr) ? T < m.L2 : true;
            std::cout << " " << ConstitutiveModel::name(m.type) << " tr A = " << sci(T, 4) << " "
                      << verdict(spd && bounded) << ";";
          }
        std::cout << std::endl;
      }

    std::cout << "plain update, extension grad u = diag(-5, 5) from A = I, dt = 0.2, Wi = 1: min eigenvalue ";
    SymmetricMatrix2 A = dealii::unit_symmetric_tensor<dim>();
    conformation::advance_conformation(A, matrix(-5, 0, 0, 5), make({Type::oldroyd_b, 0, 0, 0}), 1.0, 0.2);
    SymmetricMatrix2 Psi;
    conformation::advance_log_conformation(Psi, matrix(-5, 0, 0, 5), make({Type::oldroyd_b, 0, 0, 0}), 1.0, 0.2);
    const double plain_min = conformation::min_eigenvalue(A);
    const double log_min   = conformation::min_eigenvalue(conformation::exp(Psi));
    std::cout << fix(plain_min, 6) << " (positive definiteness lost " << verdict(plain_min < 0)
              << "); log-conformation: " << fix(log_min, 6) << " (1 + e^-0.2 (e^-2 - 1) = "
              << fix(1 + std::exp(-0.2) * (std::exp(-2.0) - 1), 6) << ") "
              << verdict(std::abs(log_min - (1 + std::exp(-0.2) * (std::exp(-2.0) - 1))), 1e-14) << std::endl;
  }



  /** Iterate an update to a steady state: blocks of 1000 steps until the change over a block is below 1e-13. */
  template <typename Step>
  unsigned int
  iterate_to_steady(SymmetricMatrix2 &X, const Step &step)
  {
    unsigned int n = 0;
    for (unsigned int block = 0; block < 2000; ++block)
      {
        const SymmetricMatrix2 before = X;
        for (unsigned int i = 0; i < 1000; ++i)
          step(X);
        n += 1000;
        if (max_abs_difference(to_sym(X), to_sym(before)) < 1e-13)
          break;
      }
    return n;
  }



  void
  test_simple_shear()
  {
    std::cout << "* Simple shear grad u = [[0, g], [0, 0]], steady state" << std::endl;
    {
      const double            Wi = 0.5, g = 4.0, s = Wi * g;
      const Sym               exact = {1 + 2 * s * s, s, 1};
      const ConstitutiveModel model = make({Type::oldroyd_b, 0, 0, 0});
      const Matrix2           L     = matrix(0, g, 0, 0);
      std::cout << "Oldroyd-B, Wi = 0.5, g = 4: exact A_xx = 1 + 2 (Wi g)^2 = " << fix(exact.xx, 1)
                << ", A_xy = Wi g = " << fix(exact.xy, 1) << ", A_yy = 1" << std::endl;
      double err_log[2];
      for (unsigned int i = 0; i < 2; ++i)
        {
          const double     dt  = (i == 0 ? 1e-3 : 5e-4);
          SymmetricMatrix2 Psi = conformation::log(model.rest_state());
          iterate_to_steady(Psi, [&](SymmetricMatrix2 &P) {
            conformation::advance_log_conformation(P, L, model, Wi, dt);
          });
          const Sym a = to_sym(conformation::exp(Psi));
          err_log[i]  = max_abs_difference(a, exact) / max_abs(exact);
          std::cout << "log-conformation, dt = " << sci(dt, 0) << ": A = " << print(a) << ", relative deviation "
                    << sci(err_log[i], 2) << " " << verdict(err_log[i], 2e-2 * dt / 1e-3) << std::endl;
        }
      std::cout << "log-conformation: deviation ratio dt / (dt/2) = " << fix(err_log[0] / err_log[1], 2)
                << " (first order) " << verdict(err_log[0] / err_log[1] > 1.8 && err_log[0] / err_log[1] < 2.2)
                << std::endl;
      SymmetricMatrix2 A = model.rest_state();
      iterate_to_steady(A, [&](SymmetricMatrix2 &X) { conformation::advance_conformation(X, L, model, Wi, 1e-3); });
      const double err = max_abs_difference(to_sym(A), exact) / max_abs(exact);
      std::cout << "plain update, dt = 1e-3: A = " << print(to_sym(A)) << ", relative deviation " << sci(err) << " "
                << verdict(err, 1e-10) << " (its fixed point is the exact steady state)" << std::endl;
    }

    std::cout << "every model, Wi = 1, g = 2: plain-update fixed point against the steady equations "
                 "Wi (L A + A L^T) = f_R(A) of Table I, and the log-conformation steady state against it"
              << std::endl;
    const double  Wi = 1.0, g = 2.0;
    const Matrix2 L  = matrix(0, g, 0, 0);
    for (const ModelCase &m : viscoelastic_models)
      {
        const ConstitutiveModel model = make(m);
        SymmetricMatrix2        A     = model.rest_state();
        iterate_to_steady(A, [&](SymmetricMatrix2 &X) { conformation::advance_conformation(X, L, model, Wi, 1e-3); });
        const Sym    a        = to_sym(A);
        const Sym    uc       = upper_convected(L, a);
        const double residual = max_abs_difference({Wi * uc.xx, Wi * uc.xy, Wi * uc.yy}, table_relaxation(m, a));
        const Sym    tau      = table_strain(m, a);
        std::cout << describe(m) << ": A = " << print(a) << ", tau_xy = " << fix(tau.xy) << ", N1 = "
                  << fix(tau.xx - tau.yy) << "; steady residual " << verdict(residual, 1e-10);
        if (m.type == Type::fene_cr)
          std::cout << "; no shear thinning, tau_xy = Wi g " << verdict(std::abs(tau.xy - Wi * g), 1e-10);
        double err[2];
        for (unsigned int i = 0; i < 2; ++i)
          {
            const double     dt  = (i == 0 ? 1e-3 : 5e-4);
            SymmetricMatrix2 Psi = conformation::log(model.rest_state());
            iterate_to_steady(Psi, [&](SymmetricMatrix2 &P) {
              conformation::advance_log_conformation(P, L, model, Wi, dt);
            });
            err[i] = max_abs_difference(to_sym(conformation::exp(Psi)), a) / max_abs(a);
          }
        std::cout << "; log-conformation deviation dt = 1e-3: " << sci(err[0], 2) << " " << verdict(err[0], 1e-2)
                  << ", ratio to dt = 5e-4: " << fix(err[0] / err[1], 2) << " "
                  << verdict(err[0] / err[1] > 1.8 && err[0] / err[1] < 2.2) << std::endl;
      }
  }
} // namespace



int
main()
{
  test_table();
  test_names_and_parameters();
  test_rest_states();
  test_eigen_log_exp();
  test_log_rate();
  test_relaxation();
  test_stiff_steps();
  test_simple_shear();
  return 0;
}
