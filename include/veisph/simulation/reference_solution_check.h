// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_simulation_reference_solution_check_h
#define veisph_simulation_reference_solution_check_h

namespace veisph
{
  struct Parameters;

  /**
   * Refuse an 'Output/Reference solution' that does not describe the case
   * (input_error() with the reason), so that errors.csv never compares with a
   * solution of another problem:
   * - 'taylor green': a Newtonian fluid without body force in a doubly
   *   periodic rectangle whose sides are whole multiples of the vortices'
   *   period 1;
   * - 'poiseuille': a Newtonian fluid between a bottom and a top wall at rest
   *   (a rectangle, periodic in x) driven by a constant body force along x;
   * - 'plane couette': a Newtonian fluid between a bottom and a top wall
   *   moving at constant speeds, periodic in x, without body force;
   * - 'plane couette steady': the same geometry with any model (the steady
   *   profile is linear for every constitutive model);
   * - 'waters king': the Poiseuille channel with an Oldroyd-B fluid.
   * None of them has circles.
   */
  void
  check_reference_solution(const Parameters &parameters);
} // namespace veisph

#endif
