// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>

#include <veisph/core/expression.h>
#include <veisph/core/input_error.h>
#include <veisph/core/physics_parameters.h>
#include <veisph/core/types.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    /** The value of an entry that may be empty: false if empty; an input error unless a number >= 0. */
    bool
    optional_number(ParameterHandler &prm, const std::string &entry, const std::string &source, double &value)
    {
      const std::string text = dealii::Utilities::trim(prm.get(entry));
      if (text.empty())
        return false;
      std::size_t end = 0;
      try
        {
          value = std::stod(text, &end);
        }
      catch (const std::exception &)
        {
          end = 0;
        }
      if (end != text.size() || !std::isfinite(value) || value < 0)
        input_error(source, "Physics", entry,
                    "'" + text + "' is not a number >= 0 (leave it empty to derive it from the other groups)");
      return true;
    }

    /** Whether the case file or a --set gave the entry @p entry of subsection Physics. */
    bool
    is_set(const std::string &entry)
    {
      return !entry_location("Physics/" + entry).empty();
    }

    /** Whether a --set gave it. */
    bool
    is_overridden(const std::string &entry)
    {
      return entry_location("Physics/" + entry).rfind("--set", 0) == 0;
    }

    /**
     * Whether @p base counts as set against the group @p derived given: a
     * --set of @p derived wins over a @p base from the case file (a resumed
     * run's used.prm states every group), so that base is derived again.
     */
    bool
    counts_against(const std::string &base, const std::string &derived)
    {
      return is_set(base) && (is_overridden(base) || !is_overridden(derived));
    }

    /** Write @p value into the entry, to 17 digits so that reading it back gives the same double. */
    void
    write_back(ParameterHandler &prm, const std::string &entry, const double value)
    {
      std::ostringstream text;
      text << std::setprecision(17) << value;
      prm.set(entry, text.str());
    }

    bool
    agree(const double a, const double b)
    {
      return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
    }
  } // namespace



  double
  PhysicsParameters::reynolds_number() const
  {
    return reynolds;
  }



  double
  PhysicsParameters::weissenberg_number() const
  {
    return weissenberg;
  }



  void
  PhysicsParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Physics");
    {
      prm.declare_entry("Viscosity ratio", "1.0", Patterns::Double(0, 1), "beta = eta_s / eta_0.");
      prm.declare_entry("Prandtl number", "1.0", Patterns::Double(0), "Pr; Re = sqrt(Ra/Pr).");
      prm.declare_entry("Rayleigh number", "1.0", Patterns::Double(0), "Ra; Re = sqrt(Ra/Pr).");
      prm.declare_entry("Elasticity number", "0.0", Patterns::Double(0), "El; Wi = El Re.");
      prm.declare_entry("Reynolds number", "", Patterns::Anything(),
                        "Re, a number > 0; empty: Re = sqrt(Ra/Pr). When given it wins: Ra = Re^2 Pr with Pr as "
                        "set (1 by default), or Pr = Ra/Re^2 if only Ra is set. Setting Re, Ra and Pr together is "
                        "refused unless Re = sqrt(Ra/Pr).");
      prm.declare_entry("Weissenberg number", "", Patterns::Anything(),
                        "Wi = lambda U/L, a number >= 0; empty: Wi = El Re. When given it wins: El = Wi/Re. Setting "
                        "Wi and El together is refused unless Wi = El Re.");
      prm.declare_entry("Body force", "0; 0", Patterns::Anything(),
                        "Body force f = (f_x; f_y) as expressions of x, y and t (muparser syntax).");
      prm.declare_entry("ALE velocity correction", "true", Patterns::Bool(),
                        "Include the shifting correction u_s . grad u of the arbitrary Lagrangian-Eulerian "
                        "momentum equation (the reference code has it disabled). It corrects the velocity for the "
                        "shifting displacement: Taylor-Green KE-rate error +1.79% instead of +2.29% at dx = 1/50, "
                        "plane Couette late-time error 6e-7 instead of 6e-5 (doc/benchmarks.md).");
    }
    prm.leave_subsection();
  }



  void
  PhysicsParameters::parse(ParameterHandler &prm, const std::string &source)
  {
    prm.enter_subsection("Physics");
    viscosity_ratio   = prm.get_double("Viscosity ratio");
    prandtl_number    = prm.get_double("Prandtl number");
    rayleigh_number   = prm.get_double("Rayleigh number");
    elasticity_number = prm.get_double("Elasticity number");
    body_force        = prm.get("Body force");
    ale_correction    = prm.get_bool("ALE velocity correction");
    require_positive(prandtl_number, source, "Physics", "Prandtl number");
    require_positive(rayleigh_number, source, "Physics", "Rayleigh number");
    parse_groups(prm, source);
    prm.leave_subsection();
    check_expression(body_force, 2, source, "Physics", "Body force");
  }



  void
  PhysicsParameters::parse_groups(ParameterHandler &prm, const std::string &source)
  {
    reynolds_given    = optional_number(prm, "Reynolds number", source, reynolds);
    weissenberg_given = optional_number(prm, "Weissenberg number", source, weissenberg);
    if (reynolds_given)
      {
        require_positive(reynolds, source, "Physics", "Reynolds number");
        const bool ra = counts_against("Rayleigh number", "Reynolds number"),
                   pr = counts_against("Prandtl number", "Reynolds number");
        if (ra && pr && !agree(reynolds, std::sqrt(rayleigh_number / prandtl_number)))
          input_error(source, "Physics", "Reynolds number",
                      number_to_string(reynolds) +
                        " contradicts 'Rayleigh number' = " + number_to_string(rayleigh_number) +
                        " and 'Prandtl number' = " + number_to_string(prandtl_number) +
                        " (Re = sqrt(Ra/Pr) = " + number_to_string(std::sqrt(rayleigh_number / prandtl_number)) +
                        "); set Re alone, or Ra and Pr");
        if (ra && !pr)
          write_back(prm, "Prandtl number", prandtl_number = rayleigh_number / (reynolds * reynolds));
        else if (!ra)
          write_back(prm, "Rayleigh number", rayleigh_number = reynolds * reynolds * prandtl_number);
      }
    else
      reynolds = std::sqrt(rayleigh_number / prandtl_number);
    if (weissenberg_given)
      {
        const bool el = counts_against("Elasticity number", "Weissenberg number");
        if (el && !agree(weissenberg, elasticity_number * reynolds))
          input_error(source, "Physics", "Weissenberg number",
                      number_to_string(weissenberg) +
                        " contradicts 'Elasticity number' = " + number_to_string(elasticity_number) +
                        " (Wi = El Re = " + number_to_string(elasticity_number * reynolds) + "); set Wi alone, or El");
        if (!el)
          write_back(prm, "Elasticity number", elasticity_number = weissenberg / reynolds);
      }
    else
      weissenberg = elasticity_number * reynolds;
  }
} // namespace veisph
