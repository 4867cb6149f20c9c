// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include "particle_system_implementation.h"

#include <fstream>

namespace veisph
{
  using namespace dealii;

  void
  ParticleSystem::save(const std::string &file_base) const
  {
    impl->handler->prepare_for_serialization();
    impl->triangulation.save(file_base);
    // deal.II's load() partitions by cell count; the weights of the last
    // repartition let load() restore the partition the run had
    if (Utilities::MPI::this_mpi_process(impl->communicator) == 0 && !impl->partition_weights.empty())
      {
        std::ofstream out(file_base + ".partition");
        for (const unsigned int w : impl->partition_weights)
          out << w << '\n';
        AssertThrow(out.good(), ExcMessage("Cannot write " + file_base + ".partition"));
      }
  }



  void
  ParticleSystem::load(const std::string &file_base)
  {
    // deal.II loads into a triangulation that holds only the coarse mesh;
    // the handler is rebuilt so that it attaches to the loaded cells
    impl->handler.reset();
    impl->triangulation.load(file_base);
    make_handler();
    impl->handler->deserialize();
    impl->expected_global = impl->handler->n_global_particles();
    impl->partition_weights.clear();
    std::ifstream in(file_base + ".partition");
    if (in)
      {
        unsigned int w;
        while (in >> w)
          impl->partition_weights.push_back(w);
        AssertThrow(impl->partition_weights.size() == impl->triangulation.n_global_active_cells(),
                    ExcMessage("The checkpoint's " + file_base + ".partition does not match the mesh."));
        repartition();
      }
  }
} // namespace veisph
