// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <deal.II/particles/data_out.h>

#include "particle_system_implementation.h"

#include <filesystem>
#include <fstream>

namespace veisph
{
  using namespace dealii;

  std::string
  ParticleSystem::write_output(const std::string &directory, const unsigned int counter) const
  {
    std::vector<std::string>                                              names;
    std::vector<DataComponentInterpretation::DataComponentInterpretation> interpretation;
    for (const auto &field : impl->layout.fields)
      for (unsigned int c = 0; c < field.n_components; ++c)
        {
          names.push_back(field.name);
          if (field.is_vector)
            interpretation.push_back(DataComponentInterpretation::component_is_part_of_vector);
          else if (field.n_components == dim * dim)
            interpretation.push_back(DataComponentInterpretation::component_is_part_of_tensor);
          else
            {
              if (field.n_components > 1)
                names.back() = field.name + "_" + std::to_string(c);
              interpretation.push_back(DataComponentInterpretation::component_is_scalar);
            }
        }
    Particles::DataOut<dim> out;
    out.build_patches(*impl->handler, names, interpretation);

    // solution-NNNNN.R.vtu per rank and solution-NNNNN.pvtu, each written
    // under a temporary name and renamed, so a file is complete or absent
    const unsigned int rank    = Utilities::MPI::this_mpi_process(impl->communicator);
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(impl->communicator);
    const std::string  base    = "solution-" + Utilities::int_to_string(counter, 5);
    {
      const std::string name = directory + "/" + base + "." + Utilities::int_to_string(rank) + ".vtu";
      {
        std::ofstream file(name + ".tmp");
        out.write_vtu(file);
        AssertThrow(file.good(), ExcMessage("Could not write " + name));
      }
      std::filesystem::rename(name + ".tmp", name);
    }
    MPI_Barrier(impl->communicator);
    const std::string pvtu = base + ".pvtu";
    if (rank == 0)
      {
        std::vector<std::string> pieces;
        for (unsigned int r = 0; r < n_ranks; ++r)
          pieces.push_back(base + "." + Utilities::int_to_string(r) + ".vtu");
        {
          std::ofstream file(directory + "/" + pvtu + ".tmp");
          out.write_pvtu_record(file, pieces);
          AssertThrow(file.good(), ExcMessage("Could not write " + pvtu));
        }
        std::filesystem::rename(directory + "/" + pvtu + ".tmp", directory + "/" + pvtu);
      }
    return pvtu;
  }



  namespace
  {
    /** Output names of the particle fields for HDF5: vectors stay vectors, the rest become scalars. */
    void
    hdf5_field_names(const PropertyLayout &layout, std::vector<std::string> &names,
                     std::vector<DataComponentInterpretation::DataComponentInterpretation> &interpretation)
    {
      const char *tensor_suffix[] = {"_xx", "_xy", "_yx", "_yy"};
      for (const auto &field : layout.fields)
        for (unsigned int c = 0; c < field.n_components; ++c)
          if (field.is_vector)
            {
              names.push_back(field.name);
              interpretation.push_back(DataComponentInterpretation::component_is_part_of_vector);
            }
          else
            {
              names.push_back(field.n_components == 1         ? field.name :
                              field.n_components == dim * dim ? field.name + tensor_suffix[c] :
                                                                field.name + "_" + std::to_string(c));
              interpretation.push_back(DataComponentInterpretation::component_is_scalar);
            }
    }
  } // namespace



  std::string
  ParticleSystem::write_hdf5(const std::string &directory, const unsigned int counter) const
  {
    std::vector<std::string>                                              names;
    std::vector<DataComponentInterpretation::DataComponentInterpretation> interpretation;
    hdf5_field_names(impl->layout, names, interpretation);
    Particles::DataOut<dim> out;
    out.build_patches(*impl->handler, names, interpretation);
    DataOutBase::DataOutFilter filter(DataOutBase::DataOutFilterFlags(false, true));
    out.write_filtered_data(filter);

    // deal.II 9.4's parallel HDF5 writer fails on a rank without particles
    // (and the others hang): write on the sub-communicator of the ranks that have some
    const unsigned int rank = Utilities::MPI::this_mpi_process(impl->communicator);
    const bool         have = impl->handler->n_locally_owned_particles() > 0;
    MPI_Comm           writers;
    int                ierr = MPI_Comm_split(impl->communicator, have ? 0 : MPI_UNDEFINED, rank, &writers);
    AssertThrowMPI(ierr);
    const std::string name = "solution-" + Utilities::int_to_string(counter, 5) + ".h5";
    const std::string path = directory + "/" + name;
    if (have)
      {
        out.write_hdf5_parallel(filter, path + ".tmp", writers);
        ierr = MPI_Comm_free(&writers);
        AssertThrowMPI(ierr);
      }
    MPI_Barrier(impl->communicator);
    if (rank == 0)
      std::filesystem::rename(path + ".tmp", path); // complete or absent
    return name;
  }



  void
  ParticleSystem::write_xdmf(const std::string &file, const std::vector<std::pair<double, std::string>> &records) const
  {
    // the entries are rebuilt from the records (so that a resumed run can
    // rewrite the index): one point "cell" per particle, the data sets as
    // DataOutFilter writes them (vectors with 3 components)
    std::vector<std::string>                                              names;
    std::vector<DataComponentInterpretation::DataComponentInterpretation> interpretation;
    hdf5_field_names(impl->layout, names, interpretation);
    const std::uint64_t    n = impl->expected_global;
    std::vector<XDMFEntry> entries;
    for (const auto &record : records)
      {
        XDMFEntry entry(record.second, record.second, record.first, n, n, 0, dim);
        entry.add_attribute("id", 1);
        for (unsigned int c = 0; c < names.size(); ++c)
          if (interpretation[c] == DataComponentInterpretation::component_is_scalar)
            entry.add_attribute(names[c], 1);
          else if (c == 0 || names[c - 1] != names[c])
            entry.add_attribute(names[c], 3);
        entries.push_back(entry);
      }
    Particles::DataOut<dim> out;
    out.write_xdmf_file(entries, file + ".tmp", MPI_COMM_SELF);
    std::filesystem::rename(file + ".tmp", file);
  }
} // namespace veisph
