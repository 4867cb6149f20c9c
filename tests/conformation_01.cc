// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors
//
// Checks the 2x2 eigen-decomposition and matrix log/exp; the Fattal-Kupferman log-conformation rate against the
// derivative of log A; the log-conformation and plain conformation updates: pure rotation, relaxation against an
// RK4 reference, robustness to stiff steps and over-stretched FENE states, and simple-shear steady states
// (Oldroyd-B analytic; the other models against the steady equations).

#include "constitutive_common.h"

namespace
{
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
        std::cout << c.name << ": lambda = " << sci(lambda[0], 6) << ", " << sci(lambda[1], 6) << "; A v = lambda v "
                  << verdict(std::max(residual, trace_error), 1e-14) << " (" << sci(std::max(residual, trace_error))
                  << "), orthonormal rotation " << verdict(orthonormality < 1e-15 && rotation) << ", ordered "
                  << verdict(ordered) << ", min_eigenvalue " << verdict(min_ev_agree)
                  << "; |exp(log A) - A|/|A| = " << sci(round_trip) << " " << verdict(round_trip, 1e-12)
                  << ", tr log A = ln det A " << verdict(log_trace, 1e-12) << std::endl;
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
      std::cout << "diag(1, 4): ordered lambda = " << fix(lambda[0], 1) << ", " << fix(lambda[1], 1) << ", v_0 = ("
                << fix(v[0][0], 1) << ", " << fix(v[0][1], 1) << ") "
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
                << verdict(throws_with(
                     [] {
                       conformation::log(to_tensor({1, 2, 1}));
                     },
                     "not positive definite"))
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
    const Matrix2                                  L     = matrix(0.3, 1.1, -0.4, -0.3);
    const std::vector<std::pair<std::string, Sym>> cases = {{"[[2.5, 0.7], [0.7, 1.3]]", {2.5, 0.7, 1.3}},
                                                            {"eigenvalues 50, 0.05 at 2 rad", rotated(50, 0.05, 2.0)},
                                                            {"eigenvalues 1 + 1e-7, 1 at 0.5 rad",
                                                             rotated(1 + 1e-7, 1, 0.5)},
                                                            {"identity", {1, 0, 1}}};
    for (const auto &[name, a] : cases)
      {
        const SymmetricMatrix2 A     = to_tensor(a);
        const Sym              E     = upper_convected(L, a);
        const double           step  = 1e-5 * std::min(1.0, conformation::min_eigenvalue(A));
        const Sym              plus  = to_sym(conformation::log(A + step * to_tensor(E)));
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
    const double           Wi     = 1.0;
    std::vector<ModelCase> models = viscoelastic_models;
    models.push_back({Type::linear_ptt, 0, 1e-6, 0});
    models.push_back({Type::exponential_ptt, 0, 1e-6, 0});
    const std::vector<std::pair<std::string, Sym>> starts = {
      {"stretched A = [[6, 2], [2, 1.5]]", {6, 2, 1.5}}, {"compressed A = [[0.5, 0.1], [0.1, 0.3]]", {0.5, 0.1, 0.3}}};
    for (const auto &[start, a0] : starts)
      {
        std::cout << start << ":" << std::endl;
        for (const ModelCase &m : models)
          {
            const ConstitutiveModel model = make(m);
            // exact schemes: any step; backward Euler: local error O(dt^2), checked in the asymptotic range
            const bool   exact  = !(m.type == Type::fene_p || m.type == Type::fene_cr);
            const double dts[2] = {exact ? 1.0 : 0.01, exact ? 0.1 : 0.005};
            double       err[2];
            for (unsigned int i = 0; i < 2; ++i)
              {
                SymmetricMatrix2 Psi = conformation::log(to_tensor(a0));
                conformation::advance_log_conformation(Psi, Matrix2(), model, Wi, dts[i]);
                const Sym reference = relax_reference(m, a0, Wi, dts[i], 20000);
                err[i] = max_abs_difference(to_sym(conformation::exp(Psi)), reference) / max_abs(reference);
              }
            std::cout << "  " << describe(m) << (exact ? " (exact)" : " (backward Euler)")
                      << ": relative error dt = " << fix(dts[0], 3) << " " << sci(err[0]) << " "
                      << verdict(err[0], exact ? 1e-12 : 1e-3) << ", dt = " << fix(dts[1], 3) << " " << sci(err[1])
                      << " " << verdict(err[1], exact ? 1e-12 : 3e-4);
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
      {"relaxation from eigenvalues 1e4, 1e-3, dt = 10 Wi",
       to_sym(conformation::log(to_tensor(rotated(1e4, 1e-3, 0.6)))), Matrix2(), 10.0},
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
            const SymmetricMatrix2 A = conformation::exp(Psi);
            const double           T = dealii::trace(A);
            const bool finite        = std::isfinite(Psi[0][0]) && std::isfinite(Psi[0][1]) && std::isfinite(Psi[1][1]);
            const bool spd           = finite && conformation::min_eigenvalue(A) > 0;
            const bool bounded       = (m.type == Type::fene_p || m.type == Type::fene_cr) ? T < m.L2 : true;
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
              << "); log-conformation: " << fix(log_min, 6)
              << " (1 + e^-0.2 (e^-2 - 1) = " << fix(1 + std::exp(-0.2) * (std::exp(-2.0) - 1), 6) << ") "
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
          iterate_to_steady(Psi,
                            [&](SymmetricMatrix2 &P) { conformation::advance_log_conformation(P, L, model, Wi, dt); });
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
    const Matrix2 L = matrix(0, g, 0, 0);
    for (const ModelCase &m : viscoelastic_models)
      {
        const ConstitutiveModel model = make(m);
        SymmetricMatrix2        A     = model.rest_state();
        iterate_to_steady(A, [&](SymmetricMatrix2 &X) { conformation::advance_conformation(X, L, model, Wi, 1e-3); });
        const Sym    a        = to_sym(A);
        const Sym    uc       = upper_convected(L, a);
        const double residual = max_abs_difference({Wi * uc.xx, Wi * uc.xy, Wi * uc.yy}, table_relaxation(m, a));
        const Sym    tau      = table_strain(m, a);
        std::cout << describe(m) << ": A = " << print(a) << ", tau_xy = " << fix(tau.xy)
                  << ", N1 = " << fix(tau.xx - tau.yy) << "; steady residual " << verdict(residual, 1e-10);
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
  test_eigen_log_exp();
  test_log_rate();
  test_relaxation();
  test_stiff_steps();
  test_simple_shear();
  return 0;
}
