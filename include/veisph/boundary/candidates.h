// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_boundary_candidates_h
#define veisph_boundary_candidates_h

#include <veisph/core/types.h>

#include <cstdint>
#include <vector>

namespace veisph
{
  /** What a neighbour candidate is. */
  enum class CandidateKind : unsigned char
  {
    real,          ///< an owned or ghost particle at its own position
    wall_mirror,   ///< reflection of a real particle in a wall patch
    corner_mirror, ///< point reflection through a convex wall-wall corner
    circle_mirror, ///< radial reflection in a circle
    periodic_image ///< a translated copy of any of the above
  };

  /**
   * Every particle that can be the neighbour j of an owned particle: the
   * owned particles [0, n_local), the ghost particles [n_local, n_real), then
   * mirror particles and periodic images. A candidate carries the values of
   * its source (a real particle, index into [0, n_real)) mapped as
   * u_c = velocity_map * u_source + velocity_offset and
   * p_c = p_source + pressure_offset.
   */
  struct CandidateSet
  {
    unsigned int n_local = 0;
    unsigned int n_real  = 0;

    std::vector<Point2>        position;
    std::vector<unsigned int>  source;
    std::vector<CandidateKind> kind;
    /** The kind of the mirror a periodic image was made from (its own kind otherwise). */
    std::vector<CandidateKind> base_kind;
    std::vector<Matrix2>       velocity_map;
    std::vector<Vector2>       velocity_offset;
    std::vector<double>        pressure_offset;
    /** Periodic translation contained in the candidate's position (zero for reals and mirrors). */
    std::vector<Vector2> shift;
    /** Unit normal of the mirroring wall (from the mirror towards the fluid), for tensor rules. */
    std::vector<Vector2> normal;
    /** A key independent of the MPI partition: fixes the summation order. */
    std::vector<std::uint64_t> key;

    unsigned int
    size() const
    {
      return position.size();
    }

    /**
     * Bounding box of the owned candidates [0, n_local), extended by
     * @p margin on every side. Returns false (and leaves lo, hi unchanged) if
     * there are no owned particles.
     */
    bool
    owned_bounding_box(const double margin, Point2 &lo, Point2 &hi) const;

    /** Reset to the real particles only, with identity maps. */
    void
    reset(const std::vector<Point2> &real_positions, const std::vector<unsigned int> &global_ids,
          const unsigned int n_local);

    /** Append one candidate derived from candidate @p parent. */
    void
    add_derived(const unsigned int parent, const Point2 &x, const CandidateKind kind, const Matrix2 &map,
                const Vector2 &offset, const double dp, const Vector2 &normal, const unsigned int code);

    /** Expand a per-real-particle velocity field to all candidates. */
    void
    expand_velocity(const std::vector<Vector2> &real_values, std::vector<Vector2> &values) const;

    /** Expand a per-real-particle pressure to all candidates (adds the pressure offsets). */
    void
    expand_pressure(const std::vector<double> &real_values, std::vector<double> &values) const;

    /**
     * Expand a per-real-particle tensor (the polymer stress) to all
     * candidates with the reference code's mirror rules ('Physics/Mirror stress = reflect'):
     * periodic images copy it; a wall or circle mirror writes it in the frame
     * Q = [n t], negates the normal row (T_nn, T_nt) and rotates back, so
     * that the momentum sums see an even reflection of the shear and normal
     * stresses along the wall; a corner mirror negates it. The mirror tensors
     * are in general not symmetric.
     */
    void
    expand_stress(const std::vector<Matrix2> &real_values, std::vector<Matrix2> &values) const;

    /**
     * Expand a per-real-particle tensor field to all candidates as the
     * physical mirror image of the tensor: a wall or circle mirror gets
     * R T R with the reflection R = I - 2 n n^T (T_nn and T_tt even, T_nt
     * odd across the wall); periodic images and corner mirrors (a point
     * reflection, R = -I) copy it. Used for the conformation (or its
     * logarithm), whose image must stay symmetric positive definite.
     */
    void
    expand_tensor_reflected(const std::vector<Matrix2> &real_values, std::vector<Matrix2> &values) const;

    /** Expand a scalar that is simply copied (periodic, even reflection). */
    void
    expand_even(const std::vector<double> &real_values, std::vector<double> &values) const;
  };
} // namespace veisph

#endif
