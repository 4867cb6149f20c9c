// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_boundary_geometry_parameters_h
#define veisph_boundary_geometry_parameters_h

#include <veisph/boundary/geometry.h>
#include <veisph/core/selection.h>
#include <veisph/core/types.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /** The names of PatchType in the case file: "wall", "periodic", "open". */
  extern const Selection<PatchType> patch_type_names;

  /** Subsection Geometry: the boundary polygon, its patches and the circles. */
  struct GeometryParameters
  {
    std::vector<Point2>    nodes;
    std::vector<PatchType> patch_types;
    std::vector<int>       periodic_partners;
    /** Tangential speed of each patch as an expression of x, y, t. */
    std::vector<std::string> patch_velocities;
    /** (centre x, centre y, signed radius, angular velocity) per circle. */
    std::vector<std::array<double, 4>> circles;

    /** Whether any patch is a wall. */
    bool
    has_walls() const;

    /**
     * The Geometry these entries describe, its patch speeds parsed as
     * functions of x, y, t; it validates itself (throws naming the entry,
     * @p source names the input).
     */
    std::unique_ptr<Geometry>
    make_geometry(const std::string &source) const;

    /** Declare the entries of subsection Geometry. */
    static void
    declare(dealii::ParameterHandler &prm);

    /**
     * Read and check them (the polygon itself is checked by Geometry);
     * @p source names the input in messages.
     */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source);

  private:
    /**
     * With 'Nodes' empty: check that there is exactly one outer circle and
     * that no patch entry was set, and clear the patch entries (their
     * defaults describe the default polygon).
     */
    void
    bounded_by_outer_circle(dealii::ParameterHandler &prm, const std::string &source);
  };
} // namespace veisph

#endif
