// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <veisph/sph/quadratic_fit.h>

#include <cmath>
#include <utility>
#include <vector>

namespace veisph
{
  void
  QuadraticFit::add(double *s, const Vector2 &d, const double w, const double *q) const
  {
    const double X = d[0] / h, Y = d[1] / h;
    const double P[n_basis] = {1, X, Y, X * X, X * Y, Y * Y};
    for (unsigned int a = 0; a < n_basis; ++a)
      for (unsigned int b = 0; b < n_basis; ++b)
        s[a * n_basis + b] += w * P[a] * P[b];
    for (unsigned int c = 0; c < n_quantities; ++c)
      for (unsigned int a = 0; a < n_basis; ++a)
        s[n_basis * n_basis + c * n_basis + a] += w * P[a] * q[c];
  }



  bool
  QuadraticFit::solve(const double *s, double *value, Vector2 *gradient) const
  {
    if (!(s[0] > 0))
      return false;
    for (const unsigned int n : {n_basis, 3u, 1u})
      if (solve_with(s, n, value, gradient))
        return true;
    return false;
  }



  bool
  QuadraticFit::eliminate(std::vector<double> &m, const unsigned int n, const unsigned int w, const double tiny,
                          std::vector<double> &z)
  {
    // Gaussian elimination with partial pivoting, for all right-hand sides at once
    for (unsigned int col = 0; col < n; ++col)
      {
        unsigned int pivot = col;
        for (unsigned int r = col + 1; r < n; ++r)
          if (std::abs(m[r * w + col]) > std::abs(m[pivot * w + col]))
            pivot = r;
        if (!(std::abs(m[pivot * w + col]) > tiny))
          return false;
        for (unsigned int c = 0; c < w; ++c)
          std::swap(m[col * w + c], m[pivot * w + c]);
        for (unsigned int r = col + 1; r < n; ++r)
          {
            const double f = m[r * w + col] / m[col * w + col];
            for (unsigned int c = col; c < w; ++c)
              m[r * w + c] -= f * m[col * w + c];
          }
      }
    z.resize(n * (w - n));
    for (unsigned int c = 0; c < w - n; ++c)
      for (unsigned int r = n; r-- > 0;)
        {
          double v = m[r * w + n + c];
          for (unsigned int b = r + 1; b < n; ++b)
            v -= m[r * w + b] * z[c * n + b];
          z[c * n + r] = v / m[r * w + r];
        }
    return true;
  }



  bool
  QuadraticFit::solve_with(const double *s, const unsigned int n, double *value, Vector2 *gradient) const
  {
    const unsigned int  nq = n_quantities, w = n + nq;
    std::vector<double> m(n * w), z;
    for (unsigned int a = 0; a < n; ++a)
      {
        for (unsigned int b = 0; b < n; ++b)
          m[a * w + b] = s[a * n_basis + b];
        for (unsigned int c = 0; c < nq; ++c)
          m[a * w + n + c] = s[n_basis * n_basis + c * n_basis + a];
      }
    // (pivots relative to the zeroth moment: the basis is scaled by h)
    if (!eliminate(m, n, w, 1e-8 * s[0], z))
      return false;
    for (unsigned int c = 0; c < nq; ++c)
      {
        value[c] = z[c * n];
        if (gradient)
          gradient[c] = n > 1 ? Vector2({z[c * n + 1] / h, z[c * n + 2] / h}) : Vector2();
      }
    return true;
  }



  bool
  QuadraticFit::anchored_gradient(const double *s, const unsigned int c, const double anchor, Vector2 &gradient) const
  {
    if (!(s[0] > 0))
      return false;
    // basis P_1..P_n (without the constant P_0), right-hand side sum w (q - anchor) P_a
    for (const unsigned int n : {n_basis - 1, 2u})
      {
        const unsigned int  w = n + 1;
        std::vector<double> m(n * w), z;
        for (unsigned int a = 0; a < n; ++a)
          {
            for (unsigned int b = 0; b < n; ++b)
              m[a * w + b] = s[(a + 1) * n_basis + b + 1];
            m[a * w + n] = s[n_basis * n_basis + c * n_basis + a + 1] - anchor * s[(a + 1) * n_basis];
          }
        if (eliminate(m, n, w, 1e-8 * s[0], z))
          {
            gradient = Vector2({z[0] / h, z[1] / h});
            return true;
          }
      }
    return false;
  }
} // namespace veisph
