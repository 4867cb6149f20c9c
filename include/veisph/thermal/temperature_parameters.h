// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_thermal_temperature_parameters_h
#define veisph_thermal_temperature_parameters_h

#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  struct GeometryParameters;

  /**
   * Subsection Temperature: the optional Boussinesq temperature field
   * (equation (1d) of the VEISPH description). 'Enable' switches the module
   * on; 'Initial temperature' is an expression of x, y; 'Patch temperatures'
   * gives the thermal condition of every patch of subsection Geometry, in
   * the order of 'Patch types' and separated by ';' as 'Patch velocities':
   * an expression of x, y, t (a fixed wall temperature) or the word
   * 'adiabatic' (zero normal flux). The entries of periodic patches are not
   * used. 'Circle temperatures' does the same for the circles of 'Geometry/Circles' (empty: all
   * adiabatic).
   */
  struct TemperatureParameters
  {
    bool        enable              = false;
    std::string initial_temperature = "0";
    /** Per patch: the wall temperature as an expression of x, y, t; empty for adiabatic (and periodic) patches. */
    std::vector<std::string> patch_temperatures;
    /** Per circle: the wall temperature as an expression of x, y, t; empty for adiabatic circles. */
    std::vector<std::string> circle_temperatures;

    /** Whether patch @p k (0-based) has a fixed temperature. */
    bool
    is_fixed(const unsigned int k) const
    {
      return k < patch_temperatures.size() && !patch_temperatures[k].empty();
    }

    /** Declare the entries of subsection Temperature. */
    static void
    declare(dealii::ParameterHandler &prm);

    /**
     * Read them and, when the module is enabled, check them against the
     * patches of @p geometry (one entry per patch; expressions that parse);
     * @p source names the input in messages. A disabled module is not checked.
     */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source, const GeometryParameters &geometry);
  };
} // namespace veisph

#endif
