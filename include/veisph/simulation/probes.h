// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_simulation_probes_h
#define veisph_simulation_probes_h

#include <deal.II/base/mpi.h>

#include <veisph/boundary/geometry.h>
#include <veisph/core/real_particles.h>
#include <veisph/io/output_parameters.h>
#include <veisph/sph/kernel.h>

#include <string>
#include <vector>

namespace veisph
{
  class PolymerStress;

  /**
   * Fields at fixed points (probes.csv, 'Output/Probe points') and along
   * straight lines (lines.csv, 'Output/Sample lines'), interpolated from the
   * fluid particles by a quadratic moving least-squares fit (QuadraticFit): at a point x,
   * f(x) = a_0 of the fit a . P(x_j - x), P = (1, X, Y, X^2, XY, Y^2), that
   * minimises sum_j W(|x_j - x|) V (f_j - a . P(x_j - x))^2 over the
   * particles in the kernel support (periodic images included). It
   * reproduces quadratic fields exactly, also near a wall where the support
   * holds fluid on one side only (a linear fit would be biased by half the
   * curvature times the kernel's second moment: 0.8% at the centre of a
   * channel at dx = 1/20). Where the fit is degenerate it falls back to the
   * linear fit, then to the Shepard average; a point with no particle in
   * its support is written as nan.
   *
   * The columns: velocity_x, velocity_y, pressure and, for viscoelastic
   * models, conformation_xx, _xy, _yy, polymer_stress_xx, _xy, _yy (tau_p
   * in the units of the momentum equation, PolymerStress::stress()) and
   * first_normal_stress_difference (tau_xx - tau_yy), interpolated
   * component by component.
   */
  class Probes
  {
  public:
    /**
     * Check that every probe point lies in the fluid (an input error
     * naming the point otherwise; points on a wall count as in). @p polymer may be null (Newtonian).
     */
    Probes(const MPI_Comm comm, const OutputParameters &output, const Geometry &geometry, const Kernel &kernel,
           const double volume, const unsigned int velocity_offset, const unsigned int pressure_offset,
           const PolymerStress *polymer, const std::string &source);

    /** Whether there is anything to write. */
    bool
    enabled() const
    {
      return !points.empty() || !lines.empty();
    }

    /**
     * Refuse probe points and sample-line ends outside the bounding box of
     * the domain (before anything is written; the constructor checks the
     * rest).
     */
    static void
    check_points(const OutputParameters &output, const Geometry &geometry, const std::string &source);

    /**
     * Start probes.csv and lines.csv (rank 0; a file the case does not ask
     * for is removed), or, for a run resumed at @p step and @p time from the
     * output directory @p resumed_from, continue them with the rows up to
     * the checkpoint (copied over if the run resumes into another
     * directory). Collective.
     */
    void
    create(const bool resumed, const unsigned int step, const double time, const std::string &resumed_from);

    /** A row per probe point at @p time if a sample is due ('Probe interval'). Collective. */
    void
    sample(const RealParticles &real, const unsigned int n_properties, const unsigned int step, const double time);

    /** The rows of every sample line at @p time (an output time). Collective. */
    void
    sample_lines(const RealParticles &real, const unsigned int n_properties, const double time);

    /** The column names after the position (velocity_x, ...). */
    const std::vector<std::string> &
    quantities() const
    {
      return names;
    }

    /**
     * The interpolated quantities at each of @p at (n_quantities() per
     * point, nan where no particle is near). Collective; the result is on
     * every rank.
     */
    std::vector<double>
    interpolate(const RealParticles &real, const unsigned int n_properties, const std::vector<Point2> &at) const;

  private:
    /** Whether @p x lies in the fluid or on its boundary (walls included). */
    bool
    in_domain(const Point2 &x) const;

    /** The quantities of one particle (properties @p p) into @p q. */
    void
    particle_values(const double *p, double *q) const;

    MPI_Comm                 communicator;
    std::string              directory;
    const Geometry          &geometry;
    const Kernel            &kernel;
    double                   volume;
    unsigned int             velocity_offset, pressure_offset;
    const PolymerStress     *polymer;
    std::vector<std::string> names;
    std::vector<Point2>      points;
    double                   interval;
    /** Every point of every line, and per point its line, index and distance s from the line's start. */
    std::vector<Point2>       lines;
    std::vector<unsigned int> line_of, index_on_line;
    std::vector<double>       distance_on_line;
    double                    last_time = 0;
  };
} // namespace veisph

#endif
