// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/exceptions.h>

#include <veisph/rheology/conformation.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace veisph
{
  namespace conformation
  {
    namespace
    {
      /**
       * S = f_0 v_0 v_0^T + f_1 v_1 v_1^T for the rotation basis of
       * eigen_decomposition() (v_1 = (-v_0y, v_0x)): with (c, s) = v_0,
       * S = [[f_0 c^2 + f_1 s^2, (f_0 - f_1) c s], [., f_0 s^2 + f_1 c^2]].
       */
      SymmetricMatrix2
      compose(const double f[2], const Vector2 vectors[2])
      {
        const double     c = vectors[0][0];
        const double     s = vectors[0][1];
        SymmetricMatrix2 S;
        S[0][0] = f[0] * c * c + f[1] * s * s;
        S[1][1] = f[0] * s * s + f[1] * c * c;
        S[0][1] = (f[0] - f[1]) * c * s;
        return S;
      }

      /** R X R^T for R = [v_0 v_1] and a symmetric X = [[x00, x01], [x01, x11]] given in the eigenbasis. */
      SymmetricMatrix2
      from_eigenbasis(const double x00, const double x01, const double x11, const Vector2 vectors[2])
      {
        SymmetricMatrix2 S;
        for (unsigned int i = 0; i < dim; ++i)
          for (unsigned int j = i; j < dim; ++j)
            S[i][j] = x00 * vectors[0][i] * vectors[0][j] + x11 * vectors[1][i] * vectors[1][j] +
                      x01 * (vectors[0][i] * vectors[1][j] + vectors[1][i] * vectors[0][j]);
        return S;
      }

      /** w(x) = x/(e^x - 1), w(0) = 1 (the divided difference of the logarithm, see log_conformation_rate). */
      inline double
      divided_log_weight(const double x)
      {
        if (x == 0.0)
          return 1.0;
        return x / std::expm1(x);
      }

      /** (grad u) A + A (grad u)^T. */
      SymmetricMatrix2
      upper_convected_rate(const SymmetricMatrix2 &A, const Matrix2 &L)
      {
        const double     LA00 = L[0][0] * A[0][0] + L[0][1] * A[1][0];
        const double     LA01 = L[0][0] * A[0][1] + L[0][1] * A[1][1];
        const double     LA10 = L[1][0] * A[0][0] + L[1][1] * A[1][0];
        const double     LA11 = L[1][0] * A[0][1] + L[1][1] * A[1][1];
        SymmetricMatrix2 S;
        S[0][0] = 2.0 * LA00;
        S[1][1] = 2.0 * LA11;
        S[0][1] = LA01 + LA10;
        return S;
      }

      /**
       * Exact relaxation factor of the exponential PTT model along D = s D**:
       * s' = -(1/Wi) exp(k s) s, s(0) = 1, k = epsilon tr D**, after h = dt/Wi.
       * Separating variables, y = ln s solves
       *   Phi(y) = Ei(-k) - Ei(-k e^y) - h = 0,   Phi'(y) = -exp(-k e^y) < 0,
       * (Ei the exponential integral, std::expint). The coefficient exp(k s)
       * lies between 1 and e^k, so y is bracketed by -h and -h e^k. Phi is
       * convex for k > 0 and concave for k < 0, so Newton's method started at
       * the end of the bracket where Phi >= 0 (k > 0) or Phi <= 0 (k < 0)
       * converges monotonically; it is safeguarded with bisection.
       */
      double
      exponential_ptt_factor(const double k, const double h)
      {
        if (h == 0.0)
          return 1.0;
        if (k == 0.0)
          return std::exp(-h);
        // y = ln s >= -700: below, s is zero for all purposes (A = I)
        const double y_a  = -h;
        const double y_b  = std::max(-h * std::exp(std::min(k, 700.0)), -700.0);
        double       lo   = std::min(y_a, y_b);
        double       hi   = std::max(y_a, y_b);
        const double Ei_k = std::expint(-k);
        const auto   Phi  = [&](const double y) { return Ei_k - std::expint(-k * std::exp(y)) - h; };
        if (Phi(lo) <= 0.0)
          return std::exp(lo);
        double y = (k > 0 ? lo : hi);
        for (unsigned int iteration = 0; iteration < 100; ++iteration)
          {
            const double F = Phi(y);
            if (F == 0.0)
              break;
            if (F > 0)
              lo = y;
            else
              hi = y;
            // Newton: y - F/Phi'(y) = y + F exp(k e^y)
            double y_new = y + F * std::exp(std::min(k * std::exp(y), 700.0));
            if (!(y_new >= lo && y_new <= hi))
              y_new = 0.5 * (lo + hi);
            // quadratic convergence: the error after a step of 1e-10 is far below round-off
            const double scale     = 1.0 + std::abs(y);
            const bool   converged = std::abs(y_new - y) <= 1e-10 * scale || hi - lo <= 1e-15 * scale;
            y                      = y_new;
            if (converged)
              break;
          }
        return std::exp(y);
      }



    } // namespace



    void
    eigen_decomposition(const SymmetricMatrix2 &A, double lambda[2], Vector2 vectors[2])
    {
      const double a = A[0][0];
      const double b = A[0][1];
      const double c = A[1][1];
      const double m = 0.5 * (a + c);
      const double d = 0.5 * (a - c);
      const double r = std::hypot(d, b);

      if (r == 0.0)
        {
          lambda[0] = lambda[1] = m;
          vectors[0]            = Vector2({1.0, 0.0});
          vectors[1]            = Vector2({0.0, 1.0});
          return;
        }

      // det A = ac - b^2 without cancellation (Kahan's fma trick)
      const double w   = b * b;
      const double det = std::fma(a, c, -w) + std::fma(-b, b, w);
      if (m >= 0)
        {
          lambda[0] = m + r;
          lambda[1] = std::min(det / lambda[0], lambda[0]);
        }
      else
        {
          lambda[1] = m - r;
          lambda[0] = std::max(det / lambda[1], lambda[1]);
        }

      Vector2 v = (d >= 0 ? Vector2({d + r, b}) : Vector2({b, r - d}));
      v /= v.norm();
      vectors[0] = v;
      vectors[1] = Vector2({-v[1], v[0]});
    }



    double
    min_eigenvalue(const SymmetricMatrix2 &A)
    {
      double  lambda[2];
      Vector2 vectors[2];
      eigen_decomposition(A, lambda, vectors);
      return lambda[1];
    }



    SymmetricMatrix2
    log(const SymmetricMatrix2 &A)
    {
      double  lambda[2];
      Vector2 vectors[2];
      eigen_decomposition(A, lambda, vectors);
      AssertThrow(lambda[1] > 0,
                  dealii::ExcMessage("conformation::log: the matrix [[" + number_to_string(A[0][0]) + ", " +
                                     number_to_string(A[0][1]) + "], [" + number_to_string(A[1][0]) + ", " +
                                     number_to_string(A[1][1]) + "]] is not positive definite (eigenvalues " +
                                     number_to_string(lambda[0]) + ", " + number_to_string(lambda[1]) + ")."));
      const double f[2] = {std::log(lambda[0]), std::log(lambda[1])};
      return compose(f, vectors);
    }



    SymmetricMatrix2
    exp(const SymmetricMatrix2 &Psi)
    {
      double  mu[2];
      Vector2 vectors[2];
      eigen_decomposition(Psi, mu, vectors);
      const double f[2] = {std::exp(mu[0]), std::exp(mu[1])};
      return compose(f, vectors);
    }



    SymmetricMatrix2
    log_conformation_rate(const SymmetricMatrix2 &Psi, const Matrix2 &grad_u)
    {
      double  p[2];
      Vector2 R[2];
      eigen_decomposition(Psi, p, R);

      // m = R^T (grad u) R
      const Vector2 L_v0 = grad_u * R[0];
      const Vector2 L_v1 = grad_u * R[1];
      const double  m00  = R[0] * L_v0;
      const double  m01  = R[0] * L_v1;
      const double  m10  = R[1] * L_v0;
      const double  m11  = R[1] * L_v1;

      // omega (ln lambda_1 - ln lambda_0) = w(delta) m01 + w(-delta) m10
      const double delta = p[0] - p[1];
      const double s     = divided_log_weight(delta) * m01 + divided_log_weight(-delta) * m10;

      return from_eigenbasis(2.0 * m00, s, 2.0 * m11, R);
    }



    void
    advance_log_conformation(SymmetricMatrix2 &Psi, const Matrix2 &grad_u, const ConstitutiveModel &model,
                             const double Wi, const double dt)
    {
      if (!model.is_viscoelastic())
        return;
      AssertThrow(Wi > 0, dealii::ExcMessage("The log-conformation update needs a Weissenberg number Wi > 0."));

      // 1.-2. upper-convected part, explicit Euler, and A** = Q diag(a**) Q^T
      const SymmetricMatrix2 Psi_star = Psi + dt * log_conformation_rate(Psi, grad_u);
      double                 mu[2];
      Vector2                Q[2];
      eigen_decomposition(Psi_star, mu, Q);

      // 3. relaxation of the eigenvalues a_k = 1 + u_k over h = dt/Wi
      const double h            = dt / Wi;
      const double E            = std::exp(-h);
      const double one_minus_E  = -std::expm1(-h);
      double       u[2]         = {std::expm1(mu[0]), std::expm1(mu[1])};
      double       log_a[2]     = {0.0, 0.0};
      bool         log_a_direct = false; // FENE-P computes ln a_k directly, the others through u_k

      switch (model.type())
        {
          case ConstitutiveModel::Type::newtonian:
            return;
          case ConstitutiveModel::Type::oldroyd_b:
            u[0] *= E;
            u[1] *= E;
            break;
          case ConstitutiveModel::Type::linear_ptt:
            {
              const double k           = model.epsilon() * (u[0] + u[1]);
              const double denominator = 1.0 + k * one_minus_E;
              AssertThrow(denominator > 0,
                          dealii::ExcMessage(
                            "Linear PTT relaxation blows up within the step: 1 + epsilon tr(A - I) = " +
                            number_to_string(1.0 + k) +
                            " < 0 (epsilon > 1/2 in compression: the model loses positive "
                            "definiteness)."));
              const double s = E / denominator;
              u[0] *= s;
              u[1] *= s;
              break;
            }
          case ConstitutiveModel::Type::giesekus:
            for (double &u_k : u)
              u_k = E * u_k / (1.0 + model.alpha() * u_k * one_minus_E);
            break;
          case ConstitutiveModel::Type::fene_p:
            {
              // backward Euler: a_k (1 + h F) = a**_k + h, F = L^2/(L^2 - T); the trace solves
              // T^2 - (L^2 (1 + h) + S) T + S L^2 = 0 with S = T** + 2h, root in (0, L^2)
              const double L2           = model.L2();
              const double a_star[2]    = {std::exp(mu[0]), std::exp(mu[1])};
              const double S            = a_star[0] + a_star[1] + 2.0 * h;
              const double x            = L2 * (1.0 + h);
              const double discriminant = (x - S) * (x - S) + 4.0 * h * L2 * S;
              const double T            = 2.0 * S * L2 / (x + S + std::sqrt(discriminant));
              for (unsigned int k = 0; k < 2; ++k)
                log_a[k] = std::log((a_star[k] + h) * (T / S));
              log_a_direct = true;
              break;
            }
          case ConstitutiveModel::Type::fene_cr:
            {
              // backward Euler along D = s D**: tau s^2 - b s + c = 0 with tau = tr D**,
              // b = L^2 - 2 + h L^2 + tau, c = L^2 - 2; root in (0, 1) with 2 + s tau < L^2
              const double L2  = model.L2();
              const double tau = u[0] + u[1];
              const double c   = L2 - 2.0;
              const double x   = c + h * L2;
              const double b   = x + tau;
              const double discriminant =
                (tau >= 0 ? (x - tau) * (x - tau) + 4.0 * tau * h * L2 : b * b - 4.0 * tau * c);
              const double s = 2.0 * c / (b + std::sqrt(discriminant));
              u[0] *= s;
              u[1] *= s;
              break;
            }
          case ConstitutiveModel::Type::exponential_ptt:
            {
              const double s = exponential_ptt_factor(model.epsilon() * (u[0] + u[1]), h);
              u[0] *= s;
              u[1] *= s;
              break;
            }
        }

      // 4. Psi = Q diag(ln a) Q^T
      if (!log_a_direct)
        for (unsigned int k = 0; k < 2; ++k)
          log_a[k] = std::log1p(u[k]);
      Psi = compose(log_a, Q);
    }



    void
    advance_conformation(SymmetricMatrix2 &A, const Matrix2 &grad_u, const ConstitutiveModel &model, const double Wi,
                         const double dt)
    {
      if (!model.is_viscoelastic())
        return;
      AssertThrow(Wi > 0, dealii::ExcMessage("The conformation update needs a Weissenberg number Wi > 0."));
      A += dt * (upper_convected_rate(A, grad_u) - (1.0 / Wi) * model.relaxation_function(A));
    }
  } // namespace conformation
} // namespace veisph
