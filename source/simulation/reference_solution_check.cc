// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <veisph/core/expression.h>
#include <veisph/core/input_error.h>
#include <veisph/simulation/parameters.h>
#include <veisph/simulation/reference_solution_check.h>

#include <cmath>

namespace veisph
{
  namespace
  {
    /** Whether the expressions @p f (n components) are a constant: the same at two points and times. */
    bool
    is_constant(const std::string &f, const unsigned int n, std::vector<double> &value)
    {
      const auto function = make_function(f, n);
      value.assign(n, 0);
      bool constant = true;
      for (unsigned int c = 0; c < n; ++c)
        {
          function->set_time(0);
          value[c] = function->value(Point2(0.123, 0.456), c);
          function->set_time(1.37);
          constant = constant && function->value(Point2(0.789, -0.321), c) == value[c];
        }
      return constant;
    }

    /** Why the geometry is not a channel (walls at the bottom and the top, periodic in x), or "". */
    std::string
    not_a_channel(const GeometryParameters &g)
    {
      if (g.nodes.size() != 4)
        return "its boundary has " + std::to_string(g.nodes.size()) + " nodes, not the four of a rectangle";
      for (unsigned int k = 0; k < 4; ++k)
        {
          const Point2 &a = g.nodes[k], &b = g.nodes[(k + 1) % 4];
          const bool    horizontal = std::abs(a[1] - b[1]) < 1e-12, vertical = std::abs(a[0] - b[0]) < 1e-12;
          if (!horizontal && !vertical)
            return "patch " + std::to_string(k + 1) + " is not axis-aligned";
          if (horizontal && g.patch_types[k] != PatchType::wall)
            return "patch " + std::to_string(k + 1) + " (horizontal) is not a wall";
          if (vertical && g.patch_types[k] != PatchType::periodic)
            return "patch " + std::to_string(k + 1) + " (vertical) is not periodic";
        }
      return "";
    }

    /** Why the geometry is not a doubly periodic rectangle with sides of whole multiples of 1, or "". */
    std::string
    not_a_periodic_box(const GeometryParameters &g)
    {
      if (g.nodes.size() != 4)
        return "its boundary has " + std::to_string(g.nodes.size()) + " nodes, not the four of a rectangle";
      for (unsigned int k = 0; k < 4; ++k)
        {
          if (g.patch_types[k] != PatchType::periodic)
            return "patch " + std::to_string(k + 1) + " is not periodic";
          const double length = (g.nodes[(k + 1) % 4] - g.nodes[k]).norm();
          if (!(length > 0.5 && std::abs(length - std::round(length)) < 1e-9))
            return "patch " + std::to_string(k + 1) + " has length " + number_to_string(length) +
                   ", not a whole multiple of the vortices' period 1";
        }
      return "";
    }

    /** Why the walls of the channel are not at rest (or, for @p steady_speeds, not of constant speed), or "". */
    std::string
    walls_not_fit(const GeometryParameters &g, const bool at_rest)
    {
      for (unsigned int k = 0; k < g.patch_velocities.size(); ++k)
        if (g.patch_types[k] == PatchType::wall)
          {
            std::vector<double> v;
            if (!is_constant(g.patch_velocities[k], 1, v))
              return "the speed of wall patch " + std::to_string(k + 1) + " changes in space or time";
            if (at_rest && v[0] != 0)
              return "wall patch " + std::to_string(k + 1) + " moves";
          }
      return "";
    }
  } // namespace



  void
  check_reference_solution(const Parameters &prm)
  {
    const ReferenceSolution solution = prm.output.reference_solution;
    if (solution == ReferenceSolution::none)
      return;
    const std::string name   = reference_solution_names.name(solution);
    const auto        refuse = [&](const std::string &describes, const std::string &why) {
      input_error(prm.source, "Output", "Reference solution",
                         "'" + name + "' describes " + describes + ", but " + why +
                           "; its errors.csv would compare with another problem (set 'Reference solution = none')");
    };
    const ConstitutiveModel::Type model = prm.rheology.model.type();
    std::vector<double>           force;
    const bool                    constant_force = is_constant(prm.physics.body_force, 2, force);
    std::string                   why;
    if (!prm.geometry.circles.empty())
      why = "the case has circles";
    if (why.empty() && prm.flow_rate.enabled())
      why = "'Flow rate control' adds a force that changes in time";
    if (solution == ReferenceSolution::taylor_green)
      {
        const std::string what = "Taylor-Green vortices of a Newtonian fluid in a doubly periodic box";
        if (why.empty() && model != ConstitutiveModel::Type::newtonian)
          why = "the model is " + ConstitutiveModel::name(model);
        if (why.empty())
          why = not_a_periodic_box(prm.geometry);
        if (why.empty() && !(constant_force && force[0] == 0 && force[1] == 0))
          why = "the case has a body force";
        if (!why.empty())
          refuse(what, why);
        return;
      }
    const bool        steady  = solution == ReferenceSolution::plane_couette_steady;
    const bool        couette = solution == ReferenceSolution::plane_couette || steady;
    const bool        oldroyd = solution == ReferenceSolution::waters_king;
    const std::string what =
      steady  ? "the steady flow between two walls moving at constant speeds, periodic in x" :
      couette ? "the start-up of Newtonian flow between two walls moving at constant speeds, periodic in x" :
      oldroyd ? "the start-up of Oldroyd-B flow between walls at rest, periodic in x, driven by a constant force "
                "along x" :
                "the start-up of Newtonian flow between walls at rest, periodic in x, driven by a constant force "
                "along x";
    const ConstitutiveModel::Type wanted = oldroyd ? ConstitutiveModel::Type::oldroyd_b :
                                                     ConstitutiveModel::Type::newtonian;
    if (why.empty() && model != wanted && !steady)
      why = "the model is " + ConstitutiveModel::name(model);
    if (why.empty())
      why = not_a_channel(prm.geometry);
    if (why.empty())
      why = walls_not_fit(prm.geometry, !couette);
    if (why.empty() && !constant_force)
      why = "the body force changes in space or time";
    if (why.empty() && force[1] != 0)
      why = "the body force has a y component";
    if (why.empty() && couette && force[0] != 0)
      why = "the case has a body force";
    if (!why.empty())
      refuse(what, why);
  }
} // namespace veisph
