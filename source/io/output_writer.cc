// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/data_out_base.h>

#include <veisph/core/files.h>
#include <veisph/io/output_writer.h>
#include <veisph/particles/particle_system.h>

#include <sstream>

namespace veisph
{
  OutputWriter::OutputWriter(const OutputParameters &parameters)
    : parameters(parameters)
  {}



  void
  OutputWriter::write(const ParticleSystem &particles, const double time, const unsigned int counter,
                      const bool is_root)
  {
    if (!parameters.write_particles)
      return;
    if (parameters.particle_format == ParticleFormat::hdf5)
      {
        records.emplace_back(time, particles.write_hdf5(parameters.directory, counter, parameters.internal_fields));
        if (is_root)
          particles.write_xdmf(parameters.directory + "/solution.xdmf", records, parameters.internal_fields);
      }
    else
      {
        const std::string pvtu = particles.write_output(parameters.directory, counter, parameters.internal_fields);
        records.emplace_back(time, pvtu);
        if (is_root)
          {
            std::ostringstream pvd;
            dealii::DataOutBase::write_pvd_record(pvd, records);
            write_atomically(parameters.directory + "/solution.pvd", pvd.str());
          }
      }
  }
} // namespace veisph
