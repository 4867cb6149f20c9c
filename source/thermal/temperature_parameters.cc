// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <veisph/boundary/geometry_parameters.h>
#include <veisph/core/expression.h>
#include <veisph/core/input_error.h>
#include <veisph/thermal/temperature_parameters.h>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    /**
     * The thermal conditions of the surfaces of one entry ('Patch temperatures' or 'Circle
     * temperatures'), one per surface: an expression checked to parse, or empty for 'adiabatic' and for
     * the surfaces that @p has_condition rejects (periodic patches).
     */
    template <typename HasCondition>
    std::vector<std::string>
    checked_conditions(const std::vector<std::string> &entries, const std::string &entry, const std::string &surface,
                       const std::string &source, const HasCondition &has_condition)
    {
      std::vector<std::string> conditions(entries.size());
      for (unsigned int k = 0; k < entries.size(); ++k)
        {
          if (!has_condition(k) || entries[k] == "adiabatic")
            continue;
          check_expression(entries[k], 1, source, "Temperature", entry,
                           " of " + surface + " " + std::to_string(k + 1) + " (or the word adiabatic)");
          conditions[k] = entries[k];
        }
      return conditions;
    }
  } // namespace



  void
  TemperatureParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Temperature");
    {
      prm.declare_entry("Enable", "false", Patterns::Bool(),
                        "Solve the temperature equation d theta/dt - u_s . grad theta = 1/sqrt(Ra Pr) lap theta "
                        "with the buoyancy theta e_y in the momentum equation (Ra and Pr of subsection Physics). "
                        "false: the scene has no temperature field.");
      prm.declare_entry("Initial temperature", "0", Patterns::Anything(),
                        "Initial temperature theta as an expression of x, y.");
      prm.declare_entry("Patch temperatures", "adiabatic; adiabatic; adiabatic; adiabatic", Patterns::Anything(),
                        "Thermal condition of each patch of subsection Geometry, in the order of 'Patch types', "
                        "separated by ';': a fixed wall temperature as an expression of x, y, t (mirror "
                        "temperature 2 theta_w - theta), or 'adiabatic' (zero normal flux, the mirror copies the "
                        "temperature). The entries of periodic patches are not used.");
      prm.declare_entry("Circle temperatures", "", Patterns::Anything(),
                        "Thermal condition of each circle of 'Geometry/Circles', in their order, separated by ';', "
                        "as 'Patch temperatures' (an expression of x, y, t, or 'adiabatic'); empty: every circle is "
                        "adiabatic. The mirrors of a fixed-temperature circle carry the quadratic extension of "
                        "theta(r) about the circle (theta_rr = -theta_r/R at a wall of constant temperature).");
    }
    prm.leave_subsection();
  }



  void
  TemperatureParameters::parse(ParameterHandler &prm, const std::string &source, const GeometryParameters &geometry)
  {
    prm.enter_subsection("Temperature");
    enable                                 = prm.get_bool("Enable");
    initial_temperature                    = prm.get("Initial temperature");
    const std::vector<std::string> entries = dealii::Utilities::split_string_list(prm.get("Patch temperatures"), ';');
    const std::string              circle_text = prm.get("Circle temperatures");
    prm.leave_subsection();
    patch_temperatures.clear();
    circle_temperatures.clear();
    if (!enable)
      return;
    check_expression(initial_temperature, 1, source, "Temperature", "Initial temperature");
    const unsigned int n_patches = geometry.patch_types.size();
    // (a domain inside an outer circle has no patches: the default entry is not asked for)
    const bool no_patches_by_default = n_patches == 0 && entry_location("Temperature/Patch temperatures").empty();
    if (entries.size() != n_patches && !no_patches_by_default)
      input_error(source, "Temperature", "Patch temperatures",
                  "has " + std::to_string(entries.size()) + " entries for " + std::to_string(n_patches) +
                    " patches of 'Geometry/Patch types'; give one per patch, separated by ';' (an expression "
                    "of x, y, t, or adiabatic)");
    patch_temperatures =
      checked_conditions(no_patches_by_default ? std::vector<std::string>() : entries, "Patch temperatures", "patch",
                         source, [&](const unsigned int k) { return geometry.patch_types[k] == PatchType::wall; });
    if (circle_text.empty())
      return;
    const std::vector<std::string> circle_entries = dealii::Utilities::split_string_list(circle_text, ';');
    const unsigned int             n_circles      = geometry.circles.size();
    if (circle_entries.size() != n_circles)
      input_error(source, "Temperature", "Circle temperatures",
                  "has " + std::to_string(circle_entries.size()) + " entries for " + std::to_string(n_circles) +
                    " circles of 'Geometry/Circles'; give one per circle, separated by ';' (an expression of x, y, "
                    "t, or adiabatic), or leave it empty");
    circle_temperatures = checked_conditions(circle_entries, "Circle temperatures", "circle", source,
                                             [](const unsigned int) { return true; });
  }
} // namespace veisph
