// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/numbers.h>

#include <veisph/io/analytic.h>

#include <cmath>
#include <complex>

namespace veisph
{
  namespace analytic
  {
    using dealii::numbers::PI;

    Vector2
    taylor_green(const Point2 &x, const double t, const double nu)
    {
      const double k = 2 * PI;
      const double a = std::exp(-2 * nu * k * k * t);
      return Vector2({-std::cos(k * x[0]) * std::sin(k * x[1]) * a, std::sin(k * x[0]) * std::cos(k * x[1]) * a});
    }



    double
    poiseuille(const double y, const double t, const double y0, const double H, const double f, const double nu)
    {
      const double e   = (y - y0) / H;
      double       sum = 0;
      for (unsigned int n = 1; n <= 2000; ++n)
        {
          const double N     = (2.0 * n - 1.0) * PI;
          const double decay = std::exp(-N * N * nu * t / (H * H));
          if (decay < 1e-300)
            break;
          sum += 32.0 / (N * N * N) * std::sin(N * e) * decay;
        }
      return f * H * H / (8 * nu) * (4 * e * (1 - e) - sum);
    }



    WatersKingModes::WatersKingModes(const double t, const double H, const double Re, const double Wi,
                                     const double beta)
      : Re(Re)
      , newtonian(Wi <= 0)
      , t(t)
    {
      if (newtonian)
        return;
      using complex                  = std::complex<double>;
      constexpr unsigned int n_modes = 400;
      N.resize(n_modes);
      G.resize(n_modes);
      for (unsigned int n = 1; n <= n_modes; ++n)
        {
          N[n - 1]           = (2.0 * n - 1.0) * PI;
          const double  k2   = N[n - 1] * N[n - 1] / (H * H);
          const double  a    = 1.0 + beta * Wi * k2 / Re;
          const complex root = std::sqrt(complex(a * a - 4.0 * Wi * k2 / Re, 0.0));
          complex       rp   = (-a + root) / (2.0 * Wi);
          complex       rm   = (-a - root) / (2.0 * Wi);
          if (std::abs(rp - rm) < 1e-12 * std::abs(rp))
            rp *= 1 + 1e-9; // repeated root: the limit is approached continuously
          const double g0 = -k2 / Re;
          G[n - 1]        = (((g0 - rm) * std::exp(rp * t) - (g0 - rp) * std::exp(rm * t)) / (rp - rm)).real();
        }
    }



    double
    WatersKingModes::velocity(const double y, const double y0, const double H, const double f) const
    {
      if (newtonian)
        return poiseuille(y, t, y0, H, f, 1.0 / Re);
      const double e   = (y - y0) / H;
      double       sum = 0;
      for (std::size_t n = 0; n < N.size(); ++n)
        sum += std::sin(N[n] * e) / (N[n] * N[n] * N[n]) * G[n];
      return f * Re * H * H / 8.0 * (4 * e * (1 - e) - 32.0 * sum);
    }



    double
    waters_king(const double y, const double t, const double y0, const double H, const double f, const double Re,
                const double Wi, const double beta)
    {
      return WatersKingModes(t, H, Re, Wi, beta).velocity(y, y0, H, f);
    }



    double
    plane_couette(const double y, const double t, const double y0, const double H, const double ub, const double ut,
                  const double nu)
    {
      const double e = (y - y0) / H;
      double       u = ub + (ut - ub) * e;
      for (unsigned int n = 1; n <= 20000; ++n)
        {
          const double nn    = static_cast<double>(n) * n;
          const double decay = std::exp(-nn * PI * PI * nu * t / (H * H));
          if (decay < 1e-18)
            break;
          const double bn = -(2.0 / (n * PI)) * (ub - ((n % 2 == 0) ? 1.0 : -1.0) * ut);
          u += bn * std::sin(n * PI * e) * decay;
        }
      return u;
    }
  } // namespace analytic
} // namespace veisph
