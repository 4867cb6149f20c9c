// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_io_output_parameters_h
#define veisph_io_output_parameters_h

#include <veisph/core/selection.h>
#include <veisph/core/types.h>

#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /** The file format of the particle output ('Output/Particle format'). */
  enum class ParticleFormat
  {
    /** solution-NNNNN.pvtu with one .vtu per rank, listed in solution.pvd. */
    vtu,
    /** One solution-NNNNN.h5 per output time (parallel HDF5), listed in solution.xdmf. */
    hdf5
  };

  /** The analytic solution errors.csv compares with ('Output/Reference solution'). */
  enum class ReferenceSolution
  {
    none,
    taylor_green,
    poiseuille,
    plane_couette,
    /** The steady linear profile between the walls: plane Couette flow of any constitutive model. */
    plane_couette_steady,
    waters_king
  };

  /** How much a run prints ('Output/Verbosity'). */
  enum class Verbosity
  {
    /** The header, warnings, errors and the final line. */
    quiet,
    /** Also a progress line every 'Progress interval' steps and the timer table. */
    normal,
    /** Also the ghost exchange per rank after the first step and every load-balancing repartition. */
    detailed
  };

  extern const Selection<ParticleFormat>    particle_format_names;
  extern const Selection<Verbosity>         verbosity_names;
  extern const Selection<ReferenceSolution> reference_solution_names;

  /** A straight line sampled at evenly spaced points ('Output/Sample lines'). */
  struct SampleLine
  {
    Point2       start;
    Point2       end;
    unsigned int n_points = 2;
  };

  /**
   * Subsection Output. internal_fields ('Internal fields') also writes the
   * fields marked internal (PropertyLayout::Visibility) into the particle
   * output.
   */
  struct OutputParameters
  {
    std::string    directory         = "veisph-run";
    double         interval          = 0.1;
    bool           write_particles   = true;
    bool           internal_fields   = false;
    ParticleFormat particle_format   = ParticleFormat::vtu;
    unsigned int   progress_interval = 100;
    Verbosity      verbosity         = Verbosity::normal;
    /** Points where probes.csv samples the fields. */
    std::vector<Point2> probe_points;
    /** Simulated time between probe samples (0: every step). */
    double probe_interval = 0;
    /** Lines sampled into lines.csv at every output time. */
    std::vector<SampleLine> sample_lines;
    /** Whether statistics.csv has the force on every wall patch. */
    bool              wall_forces        = false;
    ReferenceSolution reference_solution = ReferenceSolution::none;
    double            error_bound        = 0;
    bool              test_mode          = false;

    /** Declare the entries of subsection Output. */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check them; @p source names the input in messages. */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source);
  };
} // namespace veisph

#endif
