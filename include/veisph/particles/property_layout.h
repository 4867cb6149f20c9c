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
   *
   * The module that declares a field also says whether users see it: a
   * field is written in the particle output unless it is marked internal
   * (state of the method, such as a previous value or a gradient kept for
   * the next step; written with 'Output/Internal fields'). A module can
   * also declare derived output fields: quantities formed from a
   * particle's stored fields when the output is written, never stored
   * (so they do not touch results, checkpoints or state hashes).
   */
  struct PropertyLayout
  {
    /** Whether a stored field is written in the particle output. */
    enum class Visibility
    {
      /** Always written: a quantity users plot. */
      output,
      /** Written only with 'Output/Internal fields = true'; checkpoints store it all the same. */
      internal
    };

    /** Writes the values of an output field of one particle from its @p properties (n_properties values). */
    using Evaluator = std::function<void(const double *properties, double *values)>;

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
      /** Whether the particle output shows it (see Visibility). */
      Visibility visibility;
    };

    /** A quantity of the particle output, derived from the stored fields when the output is written. */
    struct DerivedField
    {
      std::string  name;
      unsigned int n_components;
      bool         is_vector;
      Evaluator    evaluate;
    };

    /**
     * One quantity of the particle output (a stored or a derived field):
     * a vector if is_vector, a 2x2 tensor (xx, xy, yx, yy) if it has four
     * components and is no vector, otherwise n_components scalars.
     */
    struct OutputField
    {
      std::string  name;
      unsigned int n_components;
      bool         is_vector;
      Evaluator    evaluate;
    };

    std::vector<Field>        fields;
    std::vector<DerivedField> derived_fields;
    unsigned int              n_properties = 0;

    /** Append a field and return its offset. */
    unsigned int
    add(const std::string &name, const unsigned int n_components, const bool is_vector,
        const std::function<void(const Point2 &, double *)> &initial    = {},
        const Visibility                                     visibility = Visibility::output);

    /**
     * Declare a derived output field of @p n_components values that
     * @p evaluate forms from a particle's properties. It is not stored.
     */
    void
    add_derived(const std::string &name, const unsigned int n_components, const bool is_vector,
                const Evaluator &evaluate);

    /**
     * The quantities of the particle output, in order: the stored fields
     * (without the internal ones unless @p with_internal), then the derived
     * fields.
     */
    std::vector<OutputField>
    output_fields(const bool with_internal) const;

    /** Write the initial values of every field at a particle at @p x into @p properties (n_properties values). */
    void
    initialise(const Point2 &x, double *properties) const;

    /** (name, number of components) of every field, in order: what a checkpoint records. */
    std::vector<std::pair<std::string, unsigned int>>
    signature() const;
  };
} // namespace veisph

#endif
