// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_rheology_conformation_h
#define veisph_rheology_conformation_h

#include <veisph/core/types.h>
#include <veisph/rheology/constitutive_model.h>

namespace veisph
{
  /**
   * Per-particle kernels of the conformation equation
   *   dA/dt = (grad u) A + A (grad u)^T - (1/Wi) f_R(A),      (1c)
   * with (grad u)_ab = d u_a / d x_b, in its log-conformation form
   * Psi = log A (Fattal & Kupferman 2004, 2005), and the closed-form 2x2
   * symmetric eigen-decomposition they rest on. Everything is 2D and works on
   * one particle's values; no MPI, no mesh.
   *
   * The functions are named log/exp: call them qualified
   * (conformation::log(A)) and use std::log/std::exp for scalars.
   */
  namespace conformation
  {
    /**
     * Closed-form eigen-decomposition A = sum_k lambda[k] v_k v_k^T of a
     * symmetric 2x2 matrix A = [[a, b], [b, c]], ordered lambda[0] >= lambda[1]:
     * with m = (a + c)/2, d = (a - c)/2 and r = hypot(d, b), the eigenvalue of
     * larger magnitude is m + sign(m) r and the other is det A divided by it
     * (det A = ac - b^2 evaluated with an fma, no cancellation for SPD A with
     * widely spread eigenvalues). v_0 = (d + r, b) if d >= 0, else (b, r - d),
     * normalised; v_1 = (-v_0y, v_0x), so [v_0 v_1] is a rotation.
     * If r = 0 (equal eigenvalues, A = m I) the identity basis is returned.
     *
     * @param[in] A the matrix.
     * @param[out] lambda the eigenvalues, lambda[0] >= lambda[1].
     * @param[out] vectors the orthonormal eigenvectors, vectors[k] for lambda[k].
     */
    void
    eigen_decomposition(const SymmetricMatrix2 &A, double lambda[2], Vector2 vectors[2]);

    /** The smaller eigenvalue of A (lambda[1] of eigen_decomposition()). */
    double
    min_eigenvalue(const SymmetricMatrix2 &A);

    /**
     * Matrix logarithm Psi = R diag(ln lambda_0, ln lambda_1) R^T of a
     * symmetric positive definite A = R diag(lambda_0, lambda_1) R^T. Throws
     * (AssertThrow) with the eigenvalues if A is not positive definite.
     */
    SymmetricMatrix2
    log(const SymmetricMatrix2 &A);

    /** Matrix exponential A = R diag(e^mu_0, e^mu_1) R^T of a symmetric Psi = R diag(mu_0, mu_1) R^T. */
    SymmetricMatrix2
    exp(const SymmetricMatrix2 &Psi);

    /**
     * The upper-convected part of the log-conformation equation (Fattal &
     * Kupferman 2004):
     *   dPsi/dt = Omega Psi - Psi Omega + 2 B,
     * with A = exp(Psi) = R diag(lambda_0, lambda_1) R^T, m = R^T (grad u) R,
     *   omega = (lambda_1 m_01 + lambda_0 m_10)/(lambda_1 - lambda_0),
     *   B = R diag(m_00, m_11) R^T,  Omega = R [[0, omega], [-omega, 0]] R^T.
     * In the eigenbasis the right-hand side is [[2 m_00, s], [s, 2 m_11]] with
     *   s = omega (ln lambda_1 - ln lambda_0)
     *     = w(delta) m_01 + w(-delta) m_10,  delta = ln lambda_0 - ln lambda_1 >= 0,
     *   w(x) = x/(e^x - 1), w(0) = 1,
     * which is how it is evaluated: exact for distinct eigenvalues, finite
     * (no 1/(lambda_1 - lambda_0)) when they nearly coincide, and continuous
     * at coincidence, where s = m_01 + m_10. (Setting omega = 0 when the
     * eigenvalues coincide, with R = I, would drop the symmetric off-diagonal
     * part of grad u: a fluid exactly at rest, A = I, would never build up
     * shear stress.) This is the Frechet derivative of log at A in the
     * direction (grad u) A + A (grad u)^T.
     */
    SymmetricMatrix2
    log_conformation_rate(const SymmetricMatrix2 &Psi, const Matrix2 &grad_u);

    /**
     * One step of length @p dt of the log-conformation equation
     *   dPsi/dt = Omega Psi - Psi Omega + 2 B - (1/Wi) [relaxation],
     * split as the reference code splits it (the upper-convected part first,
     * then the relaxation in the eigenbasis):
     *
     * 1. upper-convected part, explicit Euler:
     *    Psi** = Psi + dt log_conformation_rate(Psi, grad_u);
     * 2. A** = exp(Psi**) = Q diag(a**_0, a**_1) Q^T;
     * 3. relaxation dA/dt = -(1/Wi) f_R(A) over dt from A**. Every f_R of
     *    Table I is an isotropic function of A (a polynomial in A with
     *    coefficients depending on tr A), so this ODE keeps the eigenvectors Q
     *    and reduces to two scalar ODEs for the eigenvalues a_k (u_k = a_k - 1,
     *    h = dt/Wi, E = e^{-h}, T = a_0 + a_1):
     *    - Oldroyd-B, exact: u_k = E u**_k;
     *    - linear PTT, exact (D = s D** with s' = -(1/Wi)(1 + k s) s,
     *      k = epsilon tr D**): u_k = s u**_k, s = E/(1 + k (1 - E));
     *    - exponential PTT, exact (D = s D** with s' = -(1/Wi) exp(k s) s,
     *      k = epsilon tr D**): y = ln s solves Ei(-k) - Ei(-k e^y) = h
     *      (Ei the exponential integral), by Newton's method, monotone from
     *      the bracket -h, -h e^k and safeguarded by bisection;
     *    - Giesekus, exact (u' = -(1/Wi)(1 + alpha u) u for each eigenvalue):
     *      u_k = E u**_k/(1 + alpha u**_k (1 - E));
     *    - FENE-P, backward Euler a_k (1 + h F) = a**_k + h, F = L^2/(L^2 - T):
     *      summing gives a quadratic for T whose root in (0, L^2) is taken in
     *      closed form, then a_k = (a**_k + h) T/(T** + 2h), T** = tr A**;
     *    - FENE-CR, backward Euler on D = s D**:
     *      s (1 + h L^2/(L^2 - 2 - s tr D**)) = 1, the root of a quadratic in
     *      (0, 1) with 2 + s tr D** < L^2.
     *    The exact solutions keep A symmetric positive definite for any dt
     *    (linear PTT: for epsilon <= 1/2). The FENE models use backward Euler
     *    because the explicit stretch can overshoot to tr A** >= L^2, where
     *    the exact relaxation is undefined: the backward Euler steps are
     *    solvable for any A** and dt, and return A positive definite with
     *    tr A < L^2. They are first order, as is the splitting; their
     *    L^2 -> infinity limit is backward Euler Oldroyd-B, not its exact
     *    exponential.
     * 4. Psi = Q diag(ln a_0, ln a_1) Q^T (= log A, without a second decomposition).
     *
     * The Newtonian model leaves Psi unchanged (and ignores Wi). Otherwise
     * throws if Wi <= 0, and for
     * linear PTT with epsilon > 1/2 if the exact relaxation blows up within
     * the step (1 + epsilon tr(A** - I) (1 - E) <= 0).
     *
     * @param[in,out] Psi the log-conformation of one particle.
     * @param[in] grad_u the velocity gradient, grad_u[a][b] = d u_a / d x_b.
     * @param[in] model the constitutive model.
     * @param[in] Wi the Weissenberg number (> 0).
     * @param[in] dt the time step.
     */
    void
    advance_log_conformation(SymmetricMatrix2 &Psi, const Matrix2 &grad_u, const ConstitutiveModel &model,
                             const double Wi, const double dt);

    /**
     * One explicit Euler step of the plain conformation equation (1c):
     *   A <- A + dt [(grad u) A + A (grad u)^T - (1/Wi) f_R(A)],
     * for comparisons with the log-conformation update. It can lose positive
     * definiteness at high Wi (the point of the comparison); the FENE
     * relaxation functions throw when tr A reaches L^2. The Newtonian model
     * leaves A unchanged (and ignores Wi); otherwise throws if Wi <= 0.
     */
    void
    advance_conformation(SymmetricMatrix2 &A, const Matrix2 &grad_u, const ConstitutiveModel &model, const double Wi,
                         const double dt);
  } // namespace conformation
} // namespace veisph

#endif
