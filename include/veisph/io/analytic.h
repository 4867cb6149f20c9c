// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_io_analytic_h
#define veisph_io_analytic_h

#include <veisph/core/types.h>

#include <vector>

namespace veisph
{
  /** Analytic reference solutions for the verification cases (doc/cases.md). */
  namespace analytic
  {
    /**
     * Taylor-Green vortex on the unit periodic box:
     * u = -cos(2 pi x) sin(2 pi y) e^{-8 pi^2 nu t}, v = sin(2 pi x) cos(2 pi y) e^{-8 pi^2 nu t}.
     */
    Vector2
    taylor_green(const Point2 &x, const double t, const double nu);

    /**
     * Start-up of Newtonian channel flow between walls at y0 and y1 = y0 + H
     * driven by a body force f along x, from rest:
     * u = (f H^2 / 8 nu) [4 e (1 - e) - sum_{N = (2n-1) pi} 32/N^3 sin(N e) exp(-N^2 nu t / H^2)],
     * e = (y - y0)/H.
     */
    double
    poiseuille(const double y, const double t, const double y0, const double H, const double f, const double nu);

    /**
     * Start-up of Oldroyd-B channel flow (Waters & King 1970) between walls
     * at y0 and y0 + H driven by a body force f along x, from rest, in
     * VEISPH units (total viscosity 1/Re, relaxation time Wi, viscosity
     * ratio beta). Each mode obeys Wi G'' + (1 + beta Wi k^2/Re) G' + (k^2/Re) G = 0
     * with k = N/H, G(0) = 1, G'(0) = -k^2/Re; the two-root form
     * G = [(G'(0) - r-) e^{r+ t} - (G'(0) - r+) e^{r- t}]/(r+ - r-) is evaluated
     * in complex arithmetic (no overflow). u = (f Re H^2/8)[4e(1-e) - 32 sum sin(N e)/N^3 G(t)].
     * For Wi = 0 this is the Newtonian solution.
     */
    double
    waters_king(const double y, const double t, const double y0, const double H, const double f, const double Re,
                const double Wi, const double beta);

    /**
     * The y-independent part of waters_king() at one time t, formed once:
     * the wave numbers N and the mode amplitudes G(t) of its 400 modes (each
     * needs a complex square root and two complex exponentials). velocity()
     * then costs one sine per mode and gives bitwise waters_king()'s value;
     * for a whole channel of particles this is the difference between the
     * analytic comparison costing more than the time step and almost nothing.
     */
    class WatersKingModes
    {
    public:
      WatersKingModes(const double t, const double H, const double Re, const double Wi, const double beta);

      /** u at @p y for walls at y0 and y0 + H and the body force f. */
      double
      velocity(const double y, const double y0, const double H, const double f) const;

    private:
      double              Re;
      bool                newtonian;
      double              t;
      std::vector<double> N, G;
    };

    /**
     * Start-up of plane Couette flow between walls at y0 (speed ub along x)
     * and y0 + H (speed ut), from rest:
     * u = ub + (ut - ub) e + sum_n b_n sin(n pi e) exp(-n^2 pi^2 nu t / H^2),
     * b_n = -(2/(n pi)) (ub - (-1)^n ut).
     */
    double
    plane_couette(const double y, const double t, const double y0, const double H, const double ub, const double ut,
                  const double nu);
  } // namespace analytic
} // namespace veisph

#endif
