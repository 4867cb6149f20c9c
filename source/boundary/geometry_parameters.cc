// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <veisph/boundary/geometry_parameters.h>
#include <veisph/core/expression.h>
#include <veisph/core/input_error.h>

#include <algorithm>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  const Selection<PatchType> patch_type_names{{"wall", PatchType::wall},
                                              {"periodic", PatchType::periodic},
                                              {"open", PatchType::open}};



  bool
  GeometryParameters::has_walls() const
  {
    return std::find(patch_types.begin(), patch_types.end(), PatchType::wall) != patch_types.end();
  }



  void
  GeometryParameters::bounded_by_outer_circle(ParameterHandler &prm, const std::string &source)
  {
    unsigned int n_outer = 0;
    for (const auto &c : circles)
      n_outer += c[2] < 0 ? 1 : 0;
    if (n_outer != 1)
      input_error(source, "Geometry", "Nodes",
                  "is empty, so the domain must be the inside of an outer circle (a circle with radius < 0 in "
                  "'Circles'); " +
                    std::string(n_outer == 0 ? "there is none" : "there is more than one"));
    prm.enter_subsection("Geometry");
    for (const std::string entry : {"Patch types", "Periodic partners", "Patch velocities"})
      if (!entry_location("Geometry/" + entry).empty() && !dealii::Utilities::trim(prm.get(entry)).empty())
        {
          prm.leave_subsection();
          input_error(source, "Geometry", entry,
                      "describes patches, but 'Nodes' is empty: the domain is the inside of the outer circle and "
                      "has no patches; remove this entry");
        }
    // empty in used.prm too, so that it reads back as this case
    for (const std::string entry : {"Patch types", "Periodic partners", "Patch velocities"})
      prm.set(entry, "");
    prm.leave_subsection();
    patch_types.clear();
    periodic_partners.clear();
    patch_velocities.clear();
  }



  std::unique_ptr<Geometry>
  GeometryParameters::make_geometry(const std::string &source) const
  {
    if (nodes.empty())
      {
        AssertThrow(std::count_if(circles.begin(), circles.end(), [](const auto &c) { return c[2] < 0; }) == 1,
                    dealii::ExcMessage("A domain without 'Nodes' needs exactly one outer circle"));
        // the background mesh needs a box: walls at twice the outer radius from the centre, which no
        // particle comes near (so they have no mirrors)
        GeometryParameters box = *this;
        for (const auto &c : circles)
          if (c[2] < 0)
            {
              const double L = -2 * c[2];
              box.nodes      = {Point2(c[0] - L, c[1] - L), Point2(c[0] + L, c[1] - L), Point2(c[0] + L, c[1] + L),
                                Point2(c[0] - L, c[1] + L)};
            }
        box.patch_types.assign(4, PatchType::wall);
        box.periodic_partners.assign(4, 0);
        box.patch_velocities.assign(4, "0");
        return box.make_geometry(source);
      }
    std::vector<std::function<double(const Point2 &, const double)>> velocities;
    for (const auto &expression : patch_velocities)
      {
        std::shared_ptr<dealii::FunctionParser<dim>> f = make_function(expression, 1);
        velocities.emplace_back([f](const Point2 &x, const double t) {
          f->set_time(t);
          return f->value(x);
        });
      }
    std::vector<Circle> circle_list;
    for (const auto &c : circles)
      circle_list.push_back(Circle{Point2(c[0], c[1]), c[2], c[3]});
    return std::make_unique<Geometry>(nodes, patch_types, periodic_partners, velocities, circle_list, source);
  }



  void
  GeometryParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Geometry");
    {
      prm.declare_entry("Nodes", "0,0 ; 1,0 ; 1,1 ; 0,1",
                        Patterns::List(Patterns::List(Patterns::Double(), 2, 2, ","), 0, Patterns::List::max_int_value,
                                       ";"),
                        "Boundary polygon nodes 'x,y ; x,y ; ...', counter-clockwise; patch k runs from node k to "
                        "node k+1 (the last patch closes the polygon). Empty: the domain is the inside of the one "
                        "outer circle of 'Circles' (Taylor-Couette flow); the patch entries are then left out.");
      prm.declare_entry("Patch types", "wall, periodic, wall, periodic",
                        Patterns::List(Patterns::Selection(patch_type_names.pattern())),
                        "Type of each patch: wall (mirror particles, no slip with the patch velocity), periodic "
                        "(with its partner), or open (reserved for inflow, outflow and open sides; not implemented "
                        "yet and rejected). A free surface inside the walls is declared in subsection Free surface.");
      prm.declare_entry(
        "Periodic partners", "0, 4, 0, 2", Patterns::List(Patterns::Integer(0)),
        "For each patch, the number (1-based) of its periodic partner patch; 0 for non-periodic patches.");
      prm.declare_entry("Patch velocities", "0; 0; 0; 0", Patterns::Anything(),
                        "Tangential wall speed of each patch along its direction (from its start node to its end "
                        "node), as expressions of x, y, t separated by ';'.");
      prm.declare_entry("Circles", "",
                        Patterns::List(Patterns::List(Patterns::Double(), 4, 4, ","), 0, Patterns::List::max_int_value,
                                       ";"),
                        "Circles 'cx, cy, radius, omega ; ...': radius > 0 an obstacle, < 0 an outer boundary; omega > "
                        "0 rotates counter-clockwise (the reference code uses the opposite sign).");
    }
    prm.leave_subsection();
  }



  void
  GeometryParameters::parse(ParameterHandler &prm, const std::string &source)
  {
    prm.enter_subsection("Geometry");
    {
      nodes.clear();
      for (const auto &node : dealii::Utilities::split_string_list(prm.get("Nodes"), ';'))
        {
          const auto xy = dealii::Utilities::string_to_double(dealii::Utilities::split_string_list(node, ','));
          nodes.emplace_back(xy[0], xy[1]);
        }
      patch_types.clear();
      for (const auto &type : dealii::Utilities::split_string_list(prm.get("Patch types"), ','))
        patch_types.push_back(patch_type_names.parse(type));
      periodic_partners.clear();
      for (const int p :
           dealii::Utilities::string_to_int(dealii::Utilities::split_string_list(prm.get("Periodic partners"), ',')))
        periodic_partners.push_back(p);
      patch_velocities = dealii::Utilities::split_string_list(prm.get("Patch velocities"), ';');
      circles.clear();
      for (const auto &circle : dealii::Utilities::split_string_list(prm.get("Circles"), ';'))
        {
          const auto v = dealii::Utilities::string_to_double(dealii::Utilities::split_string_list(circle, ','));
          circles.push_back({{v[0], v[1], v[2], v[3]}});
        }
    }
    prm.leave_subsection();
    if (nodes.empty())
      bounded_by_outer_circle(prm, source);
    for (unsigned int k = 0; k < patch_types.size(); ++k)
      if (patch_types[k] == PatchType::open)
        input_error(source, "Geometry", "Patch types",
                    "patch " + std::to_string(k + 1) +
                      " is 'open', but open patches (inflow, outflow, open sides) are not implemented yet: "
                      "the pressure Poisson equation has no condition there and cannot be solved. Use 'wall' "
                      "or 'periodic' (a fluid with a free surface inside the walls: 'Free surface/Enable = "
                      "true')");
    for (unsigned int k = 0; k < patch_velocities.size(); ++k)
      check_expression(patch_velocities[k], 1, source, "Geometry", "Patch velocities",
                       " of patch " + std::to_string(k + 1));
  }
} // namespace veisph
