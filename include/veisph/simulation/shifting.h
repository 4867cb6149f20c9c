// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_simulation_shifting_h
#define veisph_simulation_shifting_h

#include <deal.II/base/mpi.h>

#include <veisph/core/types.h>
#include <veisph/simulation/shifting_parameters.h>
#include <veisph/sph/kernel.h>
#include <veisph/sph/neighbour_list.h>

#include <vector>

namespace veisph
{
  /**
   * Fickian particle shifting (Lind et al. 2012): dr_i = -D grad C_i with
   * D = C h^2 ('Shifting/Coefficient'; with 'Diffusion = advective' times
   * min(1, dt / dt_CFL)), |dr| <= 'Maximum shift' h. The concentration
   * gradient with the tensile correction
   * grad C_i = sum_j [1 + R (W_ij / W(dx))^n] V grad W_ij is formed by
   * NeighbourList::build() while it evaluates the kernel for the pairs.
   */
  class Shifting
  {
  public:
    Shifting(const MPI_Comm comm, const ShiftingParameters &parameters, const Kernel &kernel, const double dx);

    /** Whether particles are shifted. */
    bool
    enabled() const
    {
      return parameters.enable;
    }

    /** What NeighbourList::build() forms: the concentration gradient, or nullptr without shifting. */
    ConcentrationGradient *
    concentration_gradient();

    /**
     * The displacement dr of the @p n_local owned particles from the
     * concentration gradient of the last neighbour search (zeros without
     * shifting); @p cfl_bound is the step's CFL limit. Collective: returns
     * the largest |dr| on all ranks.
     */
    double
    compute_displacement(const double dt, const double cfl_bound, const unsigned int n_local,
                         std::vector<Vector2> &delta_r) const;

  private:
    MPI_Comm              communicator;
    ShiftingParameters    parameters;
    double                h;
    ConcentrationGradient gradient;
  };
} // namespace veisph

#endif
