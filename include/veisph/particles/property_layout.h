// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_particles_property_layout_h
#define veisph_particles_property_layout_h

#include <veisph/core/types.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace veisph
{
  /**
   * The per-particle fields a scene stores, in order. Each module declares
   * the fields its physics needs when the simulation is set up (the flow:
   * velocity and pressure; the pressure solver with 'Initial guess =
   * extrapolated': the previous pressure; the Verlet step and the wall
   * curvature correction: the pressure gradient; a viscoelastic model: the
   * conformation and, with extrapolated mirror stress, its gradients), so a
   * scene carries only what it asks for. Everything else follows from the
   * declarations: the initial values of new particles, the output fields
   * (names, vectors and tensors), what a checkpoint stores and the check
   * that a resumed case needs the same fields.
   */
  struct PropertyLayout
  {
    struct Field
    {
      /** The name in output files, checkpoints and state hashes. */
      std::string  name;
      unsigned int n_components;
      /** Written as a vector (of dim components) in the output. */
      bool is_vector;
      /** Index of the first component in a particle's properties. */
      unsigned int offset;
      /**
       * Writes the field's n_components initial values at a new lattice
       * particle at the given position; empty: zeros.
       */
      std::function<void(const Point2 &, double *)> initial;
    };

    std::vector<Field> fields;
    unsigned int       n_properties = 0;

    /** Append a field and return its offset. */
    unsigned int
    add(const std::string &name, const unsigned int n_components, const bool is_vector,
        const std::function<void(const Point2 &, double *)> &initial = {});

    /** Write the initial values of every field at a particle at @p x into @p properties (n_properties values). */
    void
    initialise(const Point2 &x, double *properties) const;

    /** (name, number of components) of every field, in order: what a checkpoint records. */
    std::vector<std::pair<std::string, unsigned int>>
    signature() const;
  };
} // namespace veisph

#endif
