// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/utilities.h>

#include <veisph/simulation/free_surface.h>

#include <algorithm>
#include <cmath>

namespace veisph
{
  using namespace dealii;

  FreeSurface::FreeSurface(const MPI_Comm comm, const FreeSurfaceParameters &prm, const Kernel &kernel_,
                           const double volume_)
    : communicator(comm)
    , parameters(prm)
    , kernel(kernel_)
    , volume(volume_)
  {}



  void
  FreeSurface::declare_fields(PropertyLayout &layout)
  {
    field = layout.add("free_surface", 1, false);
  }



  void
  FreeSurface::declare_statistics(StatisticsTable &statistics)
  {
    statistics.add_integer_column("surface_particles", [this]() { return n_global_surface; });
    statistics.add_integer_column("escapees", [this]() { return Utilities::MPI::sum(local_escapees, communicator); });
  }



  void
  FreeSurface::detect(const NeighbourList &nl, const CandidateSet &candidates, const ParticleSystem &particles,
                      RealParticles &real, const unsigned int n_properties)
  {
    const unsigned int n_local = nl.n_particles();
    const double       h       = kernel.smoothing_length();
    const double       w0      = kernel.value(0);
    ghost_values.assign(real.size(), 0.0);
    normal.resize(n_local);
    unsigned int n_surface = 0;
    for (unsigned int i = 0; i < n_local; ++i)
      {
        const Point2 &xi   = candidates.position[i];
        double        divr = 0, sum_w = 0;
        Vector2       grad;
        for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
          {
            const Vector2 r  = xi - candidates.position[nl.neighbour[k]];
            const double  dW = nl.dW[k]; // V W'(|r|) / |r|
            divr -= dW * (r * r);
            grad += dW * r;
            sum_w += kernel.value(r.norm());
          }
        const double C                                         = volume * (sum_w + w0);
        const double beta                                      = parameters.threshold + 0.5 * std::max(C - 1, -0.2);
        const bool   on                                        = divr <= beta;
        Vector2      n                                         = -h * grad;
        normal[i]                                              = n / std::max(n.norm(), 1e-8);
        ghost_values[i]                                        = on ? 1.0 : 0.0;
        real.properties[std::size_t(i) * n_properties + field] = ghost_values[i];
        n_surface += on ? 1 : 0;
      }
    particles.update_ghosts(ghost_values, 1);
    flag.resize(real.size());
    for (unsigned int c = 0; c < real.size(); ++c)
      flag[c] = ghost_values[c] != 0 ? 1 : 0;
    // the particles within one support of the surface (a surface particle among their neighbours)
    near.assign(n_local, 0);
    for (unsigned int i = 0; i < n_local; ++i)
      {
        near[i] = flag[i];
        for (std::size_t k = nl.start[i]; k < nl.start[i + 1] && !near[i]; ++k)
          near[i] = flag[candidates.source[nl.neighbour[k]]];
      }
    n_global_surface = Utilities::MPI::sum(n_surface, communicator);
  }



  void
  FreeSurface::restrict_shifting(std::vector<Vector2> &delta_r) const
  {
    for (unsigned int i = 0; i < normal.size() && i < delta_r.size(); ++i)
      if (near[i])
        delta_r[i] -= (delta_r[i] * normal[i]) * normal[i];
  }
} // namespace veisph
