// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_io_reference_errors_h
#define veisph_io_reference_errors_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/mpi.h>

#include <veisph/boundary/geometry.h>
#include <veisph/core/real_particles.h>
#include <veisph/io/output_parameters.h>

#include <cstdint>
#include <fstream>
#include <string>

namespace veisph
{
  struct PhysicsParameters;

  /**
   * errors.csv: the velocity error against the analytic solution of
   * 'Output/Reference solution' at every output time (relative L2 and
   * L-infinity errors, absolute while the analytic field is still zero, and
   * the kinetic energy of both), and the largest L-infinity error since the
   * start for 'Output/Error bound'. Rank 0 writes the file.
   */
  class ReferenceErrors
  {
  public:
    /**
     * @param force_x the x body force of the channel solutions (constant)
     * @param viscosity the total kinematic viscosity 1/Re
     * @param volume the particle volume dx^2
     */
    ReferenceErrors(const MPI_Comm comm, const OutputParameters &output, const PhysicsParameters &physics,
                    const Geometry &geometry, const double force_x, const double viscosity, const double volume);

    /** Whether the case compares with a reference solution. */
    bool
    enabled() const
    {
      return solution != ReferenceSolution::none;
    }

    /** Start @p file with the header row (rank 0). */
    void
    create(const std::string &file);

    /** Continue @p file, which holds the rows written so far (rank 0). */
    void
    append(const std::string &file);

    /** Bytes written so far (rank 0; 0 if the file is not open), for a checkpoint. */
    std::uintmax_t
    bytes();

    /**
     * Compare the owned particles of @p real at @p time with the reference
     * and write the row (collective); in test mode also print the errors
     * on @p pcout.
     */
    void
    evaluate(const RealParticles &real, const unsigned int n_properties, const unsigned int velocity_offset,
             const double time, const dealii::ConditionalOStream &pcout);

    /** The largest velocity L-infinity error after t = 0. */
    double max_linf_error = 0;

  private:
    MPI_Comm          communicator;
    bool              is_root;
    ReferenceSolution solution;
    bool              test_mode;
    const Geometry   &geometry;
    double            reynolds_number, weissenberg_number, viscosity_ratio;
    double            force_x;
    double            viscosity;
    double            volume;
    std::string       file_name;
    std::ofstream     file;
  };
} // namespace veisph

#endif
