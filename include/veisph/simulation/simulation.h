// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_simulation_simulation_h
#define veisph_simulation_simulation_h

#include <deal.II/base/mpi.h>

#include <veisph/core/types.h>
#include <veisph/simulation/parameters.h>

#include <memory>
#include <string>
#include <vector>

namespace veisph
{
  /**
   * One simulation: builds the modules a case needs from a Parameters set
   * (geometry, particles and their fields, kernel and neighbour lists,
   * shifting, the polymer stress of viscoelastic scenes, the pressure solver,
   * the output tables and checkpoints) and runs the time loop. Each step is
   * the projection step of doc/design.md, a list of phases each under its
   * own timer section.
   */
  class Simulation
  {
  public:
    /**
     * @param parameters the parsed case
     * @param original_input the input text as given (written to original.prm)
     * @param used_parameters every value in force in .prm syntax (used.prm)
     */
    Simulation(const MPI_Comm comm, const Parameters &parameters, const std::string &original_input,
               const std::string &used_parameters);
    ~Simulation();

    /** Run to the end time. Throws on failure. */
    void
    run();

    /** Ids, positions and velocities of the locally owned particles (after run()). */
    void
    get_state(std::vector<unsigned int> &ids, std::vector<Point2> &positions, std::vector<Vector2> &velocities) const;

  private:
    struct Implementation;
    std::unique_ptr<Implementation> impl;
  };
} // namespace veisph

#endif
