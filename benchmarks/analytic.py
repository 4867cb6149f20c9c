#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# SPDX-FileCopyrightText: Copyright (c) 2026 The veisph authors
"""Analytic reference solutions for the veisph verification cases.

All functions are vectorised over numpy arrays and use veisph's dimensionless
units: lengths in the channel width or box side L, velocities in U, times in
L/U, Re = sqrt(Ra/Pr), Wi = El Re, beta = eta_s/eta_0.  The Oldroyd-B start-up
series is that of Waters & King (1970, Rheol. Acta 9:345-355), written in the
overflow-free two-root form of each mode; the Taylor-Green field is the
classic decaying solution (kinetic energy rate 16 pi^2/Re in the unit box).
doc/benchmarks.md compares veisph against them.  Run this file to print the
reference values and check them against the tabulated ones::

    /usr/bin/python3 benchmarks/analytic.py
"""

import numpy as np


def _odd_wavenumbers(nterms):
    """Return the Poiseuille mode wavenumbers N = (2n-1) pi, n = 1..nterms."""
    return (2.0 * np.arange(1, nterms + 1) - 1.0) * np.pi


def _poiseuille_series(y, modes, wavenumbers):
    """Evaluate 4y(1-y) - sum_n 32 sin(N y)/N^3 G_n for channel walls y=0, 1.

    @param y            positions, any shape
    @param modes        G_n(t), shape (..., nterms) broadcastable against y
    @param wavenumbers  N, shape (nterms,)
    """
    y = np.asarray(y, dtype=float)[..., None]
    series = np.sum(32.0 * np.sin(wavenumbers * y) / wavenumbers**3 * modes,
                    axis=-1)
    return 4.0 * y[..., 0] * (1.0 - y[..., 0]) - series


def poiseuille_newtonian(y, t, f=8.0, nu=1.0, nterms=400):
    """Start-up of Newtonian plane Poiseuille flow from rest.

    Walls at y=0 and y=1, body force f, kinematic viscosity nu:
    u = f/(8 nu) [4y(1-y) - sum_{N=(2n-1)pi} 32/N^3 sin(N y) exp(-N^2 nu t)].
    y and t broadcast against each other.
    """
    wavenumbers = _odd_wavenumbers(nterms)
    t = np.asarray(t, dtype=float)[..., None]
    modes = np.exp(-wavenumbers**2 * nu * t)
    return f / (8.0 * nu) * _poiseuille_series(y, modes, wavenumbers)


def waters_king(y, t, f=8.0, Re=1.0, Wi=1.0, beta=0.1, nterms=400):
    """Start-up of Oldroyd-B plane Poiseuille flow (Waters & King 1970).

    Walls at y=0 and y=1, body force f, total viscosity 1/Re, relaxation time
    Wi, viscosity ratio beta.  Each mode G_n obeys
    Wi G'' + (1 + beta Wi N^2/Re) G' + (N^2/Re) G = 0, G(0)=1, G'(0)=-N^2/Re,
    and is evaluated in the overflow-free two-root form
    G = [(G'(0)-r-) e^{r+ t} - (G'(0)-r+) e^{r- t}]/(r+ - r-)
    with complex arithmetic (real part taken).  u = f Re/8 [4y(1-y) - ...].
    Wi = 0 gives the Newtonian solution with nu = 1/Re.  Valid at any Wi.
    """
    if Wi == 0.0:
        return poiseuille_newtonian(y, t, f=f, nu=1.0 / Re, nterms=nterms)
    wavenumbers = _odd_wavenumbers(nterms)
    stiffness = wavenumbers**2 / Re
    damping = 1.0 + beta * Wi * stiffness
    root = np.sqrt(damping.astype(complex)**2 - 4.0 * Wi * stiffness)
    r_plus = (-damping + root) / (2.0 * Wi)
    r_minus = (-damping - root) / (2.0 * Wi)
    slope0 = -stiffness
    t = np.asarray(t, dtype=float)[..., None]
    modes = ((slope0 - r_minus) * np.exp(r_plus * t)
             - (slope0 - r_plus) * np.exp(r_minus * t)) / (r_plus - r_minus)
    return f * Re / 8.0 * _poiseuille_series(y, modes.real, wavenumbers)


def plane_couette(y, t, nu=1.0, nterms=2000):
    """Start-up of plane Couette flow from rest.

    Walls at y=-1/2 (velocity -1) and y=+1/2 (velocity +1):
    u = 2y + sum_{n even >= 2} 4/(n pi) sin(n pi (y+1/2)) exp(-n^2 pi^2 nu t).
    The series converges slowly at t=0 (Gibbs); use t > 0 or many terms.
    """
    k = 2.0 * np.arange(1, nterms + 1) * np.pi
    y = np.asarray(y, dtype=float)
    t = np.asarray(t, dtype=float)[..., None]
    modes = 4.0 / k * np.exp(-k**2 * nu * t)
    series = np.sum(modes * np.sin(k * (y[..., None] + 0.5)), axis=-1)
    return 2.0 * y + series


def taylor_green(x, y, t, Re=100.0):
    """Taylor-Green vortex in the unit periodic box, returns (u, v).

    u = -cos(2 pi x) sin(2 pi y) e^{-8 pi^2 t/Re},
    v =  sin(2 pi x) cos(2 pi y) e^{-8 pi^2 t/Re}.
    """
    decay = np.exp(-8.0 * np.pi**2 * np.asarray(t, dtype=float) / Re)
    kx = 2.0 * np.pi * np.asarray(x, dtype=float)
    ky = 2.0 * np.pi * np.asarray(y, dtype=float)
    return -np.cos(kx) * np.sin(ky) * decay, np.sin(kx) * np.cos(ky) * decay


def taylor_green_ke_rate(Re=100.0):
    """Kinetic-energy decay rate of the Taylor-Green vortex, 16 pi^2/Re."""
    return 16.0 * np.pi**2 / Re


def _extremum(function, t_low, t_high, find_max=True, samples=20001):
    """Locate the extremum of a scalar function of t on [t_low, t_high]."""
    times = np.linspace(t_low, t_high, samples)
    values = function(times)
    index = np.argmax(values) if find_max else np.argmin(values)
    return times[index], values[index]


def _self_check():
    """Print reference values and compare them with values tabulated here.

    The tabulated values were computed independently from the same series
    (independently coded forms of the Waters & King solution agree to 1e-6).
    """
    failures = []

    def check(label, value, expected, tolerance):
        ok = abs(value - expected) <= tolerance
        if not ok:
            failures.append(label)
        print(f"  {label:<42s} {value:12.6f}  expected {expected:<10.6g}"
              f"  {'ok' if ok else 'FAIL'}")

    print("Newtonian Poiseuille, f=8, nu=1, centre line u(1/2,t)")
    for t, expected in [(0.01, 0.07999), (0.02, 0.15923), (0.05, 0.37039),
                        (0.1, 0.61535), (0.2, 0.85664), (0.5, 0.99258)]:
        check(f"t={t}", float(poiseuille_newtonian(0.5, t)), expected, 1e-5)
    check("Waters-King Wi=0 == Newtonian, t=0.2",
          float(waters_king(0.5, 0.2, Wi=0.0)), 0.85664, 1e-5)

    print("Waters-King, Re=1, Wi=1, beta=0.1, centre line u(1/2,t)")
    table = [(0.05, 0.40000), (0.1, 0.79985), (0.2, 1.57853), (0.25, 1.92940),
             (0.3, 2.23317), (0.4, 2.66079), (0.5, 2.83708), (0.6, 2.79687),
             (0.75, 2.45415), (1.0, 1.55704), (1.25, 0.75971), (1.5, 0.38342),
             (1.75, 0.43918), (2.0, 0.73225), (2.5, 1.20212), (3.0, 1.11896),
             (4.0, 0.94976), (6.0, 0.99197), (10.0, 0.99985)]
    for t, expected in table:
        check(f"t={t}", float(waters_king(0.5, t)), expected, 1e-5)
    t_max, u_max = _extremum(lambda times: waters_king(0.5, times), 0.3, 0.8)
    t_min, u_min = _extremum(lambda times: waters_king(0.5, times), 1.2, 2.0,
                             find_max=False)
    check("first maximum u_c", u_max, 2.8454, 1e-4)
    check("first maximum time", t_max, 0.528, 1e-3)
    check("first minimum u_c", u_min, 0.3611, 1e-4)
    check("first minimum time", t_min, 1.582, 1e-3)

    print("Waters-King, other parameter sets: max u_c and its time")
    for Re, Wi, beta, expected_u, expected_t in [
            (1.0, 0.1, 0.1, 1.2426, 0.238), (1.0, 0.5, 0.1, 2.2196, 0.398),
            (1.0, 1.0, 0.5, 1.5580, 0.473), (0.1, 1.0, 1.0 / 9.0, 5.4214, 0.129)]:
        u_n = Re  # steady centre-line velocity f Re/8 with f = 8
        t_peak, u_peak = _extremum(
            lambda times: waters_king(0.5, times, Re=Re, Wi=Wi, beta=beta) / u_n,
            0.0, 1.0)
        check(f"Re={Re} Wi={Wi} beta={beta:.4g} max", u_peak, expected_u, 1e-4)
        check(f"Re={Re} Wi={Wi} beta={beta:.4g} t", t_peak, expected_t, 1e-3)

    print("Waters-King, high Wi (Re=1, beta=0.1)")
    for Wi, times, values in [
            (10.0, [0.5, 1, 2, 5, 10, 20],
             [3.6278, 5.4366, 4.8783, 0.3846, 1.0472, 0.9998]),
            (100.0, [0.5, 1, 2, 5, 10, 20, 50],
             [3.6965, 6.0809, 8.1295, 7.5270, 4.8202, 2.2500, 1.0436])]:
        for t, expected in zip(times, values):
            check(f"Wi={Wi:g} t={t}", float(waters_king(0.5, t, Wi=Wi)),
                  expected, 1e-4)

    print("Plane Couette, nu=1")
    y = np.linspace(-0.4, 0.4, 9)
    check("max |u(y,0)| on |y|<=0.4",
          float(np.max(np.abs(plane_couette(y, 0.0)))), 0.0, 2e-3)
    check("max |u(y,5) - 2y|",
          float(np.max(np.abs(plane_couette(y, 5.0) - 2.0 * y))), 0.0, 1e-12)
    # only the n=2 mode survives at y=1/4, t=0.1 (n=4 vanishes, n=6 ~ 1e-16)
    check("u(1/4, 0.1)", float(plane_couette(0.25, 0.1)),
          0.5 - 2.0 / np.pi * np.exp(-0.4 * np.pi**2), 1e-12)

    print("Taylor-Green, Re=100")
    x, yy = np.meshgrid((np.arange(200) + 0.5) / 200, (np.arange(200) + 0.5) / 200)
    kinetic = [np.mean(np.sum(np.square(taylor_green(x, yy, t)), axis=0))
               for t in (0.0, 1.0)]
    check("KE decay rate 16 pi^2/Re", taylor_green_ke_rate(), 1.57914, 1e-5)
    check("KE rate from the field", np.log(kinetic[0] / kinetic[1]),
          1.57914, 1e-5)
    for t, expected in [(0.5, 0.673825), (1.0, 0.454041), (2.0, 0.206153),
                        (5.0, 0.019296)]:
        u, v = taylor_green(0.0, 0.25, t)
        check(f"|u|max(t={t})", float(np.hypot(u, v)), expected, 1e-6)

    if failures:
        raise SystemExit(f"{len(failures)} self-check failure(s): {failures}")
    print("all self-checks passed")


if __name__ == "__main__":
    _self_check()
