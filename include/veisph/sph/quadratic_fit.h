// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_sph_quadratic_fit_h
#define veisph_sph_quadratic_fit_h

#include <veisph/core/types.h>

#include <vector>

namespace veisph
{
  /**
   * A moving least-squares fit of particle values around a point x: the
   * coefficients a of a . P(d), P = (1, X, Y, X^2, XY, Y^2) with (X, Y) =
   * d/h and d = x_j - x, that minimise sum_j w_j (q_j - a . P(d_j))^2 for
   * each of n quantities q. a_0 is the value at x and (a_1, a_2)/h its
   * gradient. The fit reproduces quadratic fields exactly, also with
   * particles on one side of x only (at a wall).
   *
   * The sums are kept in a caller's buffer of stride() doubles per point,
   * so that many points can be accumulated at once and summed over the
   * ranks in one reduction.
   */
  class QuadraticFit
  {
  public:
    static constexpr unsigned int n_basis = 6;

    /** A fit of @p n_quantities quantities with length scale @p h. */
    QuadraticFit(const unsigned int n_quantities, const double h)
      : n_quantities(n_quantities)
      , h(h)
    {}

    /** Doubles per point: the moments sum w P P^T, then sum w q P of each quantity. */
    unsigned int
    stride() const
    {
      return n_basis * n_basis + n_basis * n_quantities;
    }

    /** Add the particle at displacement @p d with weight @p w and quantities @p q to the sums @p s. */
    void
    add(double *s, const Vector2 &d, const double w, const double *q) const;

    /**
     * The values (n_quantities) and, if @p gradient is not null, the
     * gradients of the fit with the sums @p s. Where the quadratic fit is
     * degenerate the linear one is used, then the weighted average (zero
     * gradient). False if there was no particle (the outputs are left
     * alone).
     */
    bool
    solve(const double *s, double *value, Vector2 *gradient = nullptr) const;

    /**
     * The gradient of quantity @p c's fit with its value at x fixed to
     * @p anchor (a known boundary value): the coefficients of P_1..P_5
     * minimise sum_j w_j (q_j - anchor - a . P(d_j))^2. With the value
     * known, the one-sided fit at a wall gives the gradient to about a third
     * of the error of the free fit. Falls back to the linear basis, then
     * returns false (gradient left alone).
     */
    bool
    anchored_gradient(const double *s, const unsigned int c, const double anchor, Vector2 &gradient) const;

  private:
    /** The fit with the first @p n basis functions; false if degenerate. */
    bool
    solve_with(const double *s, const unsigned int n, double *value, Vector2 *gradient) const;

    /**
     * Solve the n x n system in the first n columns of the n x w matrix @p m
     * for its w - n right-hand sides (columns n..w-1), in place: on return
     * @p z holds the solution of right-hand side @p c at z[c * n ...]. False
     * if a pivot is below @p tiny.
     */
    static bool
    eliminate(std::vector<double> &m, const unsigned int n, const unsigned int w, const double tiny,
              std::vector<double> &z);

    unsigned int n_quantities;
    double       h;
  };
} // namespace veisph

#endif
