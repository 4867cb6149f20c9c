// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include "particle_system_implementation.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <tuple>

namespace veisph
{
  using namespace dealii;

  namespace
  {
    /**
     * One data array of the particle output: its name, the output field it
     * comes from and, for each of its components, the field's component it
     * holds (-1: a zero, the z components of 2D vectors and tensors).
     */
    struct OutputArray
    {
      std::string      name;
      unsigned int     field;
      std::vector<int> component;
      /** A vector (of dim components) in the HDF5 output. */
      bool is_vector;
    };

    /**
     * The data arrays of @p fields: vectors with three components in vtu
     * (z = 0) and dim in HDF5 (deal.II pads them to three); 2x2 tensors as
     * one array of nine components in vtu (3x3, row by row, as deal.II
     * writes tensors) and as the scalars NAME_xx, NAME_xy, NAME_yx, NAME_yy
     * in HDF5 (deal.II 9.4 would drop a component of a tensor there); other
     * fields of several components as the scalars NAME_0, NAME_1, ...
     */
    std::vector<OutputArray>
    output_arrays(const std::vector<PropertyLayout::OutputField> &fields, const bool vtu)
    {
      const char              *tensor_suffix[] = {"_xx", "_xy", "_yx", "_yy"};
      std::vector<OutputArray> arrays;
      for (unsigned int f = 0; f < fields.size(); ++f)
        {
          const auto &field = fields[f];
          if (field.is_vector)
            arrays.push_back({field.name, f, vtu ? std::vector<int>{0, 1, -1} : std::vector<int>{0, 1}, true});
          else if (field.n_components == 1)
            arrays.push_back({field.name, f, {0}, false});
          else if (field.n_components == dim * dim && vtu)
            arrays.push_back({field.name, f, {0, 1, -1, 2, 3, -1, -1, -1, -1}, false});
          else
            for (unsigned int c = 0; c < field.n_components; ++c)
              arrays.push_back({field.name + (field.n_components == dim * dim ? std::string(tensor_suffix[c]) :
                                                                                "_" + std::to_string(c)),
                                f,
                                {int(c)},
                                false});
        }
      return arrays;
    }



    /** The owned particles of a rank, as the output writes them, in the handler's order. */
    struct OutputColumns
    {
      std::vector<std::int64_t> ids;
      /** x, y, 0 of every particle. */
      std::vector<double> points;
      /** For every output array: its components, particle by particle. */
      std::vector<std::vector<double>> values;
    };

    /** The ids, positions and the values of @p arrays of the owned particles of @p handler. */
    OutputColumns
    collect(const Particles::ParticleHandler<dim> &handler, const std::vector<PropertyLayout::OutputField> &fields,
            const std::vector<OutputArray> &arrays)
    {
      const std::size_t n = handler.n_locally_owned_particles();
      OutputColumns     columns;
      columns.ids.reserve(n);
      columns.points.reserve(3 * n);
      columns.values.resize(arrays.size());
      for (unsigned int a = 0; a < arrays.size(); ++a)
        columns.values[a].reserve(n * arrays[a].component.size());
      std::vector<std::vector<double>> field_values(fields.size());
      for (unsigned int f = 0; f < fields.size(); ++f)
        field_values[f].resize(fields[f].n_components);
      for (auto particle = handler.begin(); particle != handler.end(); ++particle)
        {
          columns.ids.push_back(particle->get_id());
          const Point<dim> x = particle->get_location();
          columns.points.insert(columns.points.end(), {x[0], x[1], 0.0});
          const double *properties = particle->get_properties().data();
          for (unsigned int f = 0; f < fields.size(); ++f)
            fields[f].evaluate(properties, field_values[f].data());
          for (unsigned int a = 0; a < arrays.size(); ++a)
            for (const int c : arrays[a].component)
              columns.values[a].push_back(c < 0 ? 0.0 : field_values[arrays[a].field][c]);
        }
      return columns;
    }



    /** Append the base64 encoding of @p n bytes at @p data to @p out (padded with '='). */
    void
    append_base64(std::string &out, const unsigned char *data, const std::size_t n)
    {
      static const char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
      for (std::size_t i = 0; i < n; i += 3)
        {
          const unsigned int b1 = i + 1 < n ? data[i + 1] : 0, b2 = i + 2 < n ? data[i + 2] : 0;
          const unsigned int triple = (static_cast<unsigned int>(data[i]) << 16) | (b1 << 8) | b2;
          out += table[(triple >> 18) & 63];
          out += table[(triple >> 12) & 63];
          out += i + 1 < n ? table[(triple >> 6) & 63] : '=';
          out += i + 2 < n ? table[triple & 63] : '=';
        }
    }



    /**
     * A DataArray of inline binary data: the UInt64 byte count and the
     * values, base64-encoded one after the other (as VTK writes them).
     */
    template <typename T>
    void
    write_data_array(std::ostream &out, const std::string &type, const std::string &name,
                     const unsigned int n_components, const std::vector<T> &values)
    {
      out << "        <DataArray type=\"" << type << "\"";
      if (!name.empty())
        out << " Name=\"" << name << "\"";
      if (n_components != 1)
        out << " NumberOfComponents=\"" << n_components << "\"";
      out << " format=\"binary\">\n          ";
      const std::uint64_t bytes = values.size() * sizeof(T);
      std::string         encoded;
      append_base64(encoded, reinterpret_cast<const unsigned char *>(&bytes), sizeof(bytes));
      append_base64(encoded, reinterpret_cast<const unsigned char *>(values.data()), bytes);
      out << encoded << "\n        </DataArray>\n";
    }



    /** The opening of a VTK XML file of @p type. */
    std::string
    vtk_file_header(const std::string &type)
    {
      const std::uint16_t one    = 1;
      const bool          little = *reinterpret_cast<const unsigned char *>(&one) == 1;
      return "<?xml version=\"1.0\"?>\n<VTKFile type=\"" + type + "\" version=\"1.0\" byte_order=\"" +
             (little ? "LittleEndian" : "BigEndian") + "\" header_type=\"UInt64\">\n";
    }



    /**
     * One rank's piece: the particles as VTK_VERTEX cells, the id as Int64,
     * positions and fields as Float64. A rank without particles writes an
     * empty but complete piece.
     */
    void
    write_vtu_piece(std::ostream &out, const OutputColumns &columns, const std::vector<OutputArray> &arrays)
    {
      const std::size_t n = columns.ids.size();
      out << vtk_file_header("UnstructuredGrid") << "  <UnstructuredGrid>\n"
          << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n"
          << "      <PointData>\n";
      write_data_array(out, "Int64", "id", 1, columns.ids);
      for (unsigned int a = 0; a < arrays.size(); ++a)
        write_data_array(out, "Float64", arrays[a].name, arrays[a].component.size(), columns.values[a]);
      out << "      </PointData>\n      <Points>\n";
      write_data_array(out, "Float64", "", 3, columns.points);
      out << "      </Points>\n      <Cells>\n";
      std::vector<std::int64_t> connectivity(n), offsets(n);
      for (std::size_t i = 0; i < n; ++i)
        {
          connectivity[i] = i;
          offsets[i]      = i + 1;
        }
      write_data_array(out, "Int64", "connectivity", 1, connectivity);
      write_data_array(out, "Int64", "offsets", 1, offsets);
      write_data_array(out, "UInt8", "types", 1, std::vector<std::uint8_t>(n, 1)); // VTK_VERTEX
      out << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
    }



    /** The .pvtu record: the arrays of the pieces and their file names. */
    void
    write_pvtu_record(std::ostream &out, const std::vector<OutputArray> &arrays, const std::vector<std::string> &pieces)
    {
      out << vtk_file_header("PUnstructuredGrid") << "  <PUnstructuredGrid GhostLevel=\"0\">\n"
          << "    <PPointData>\n"
          << "      <PDataArray type=\"Int64\" Name=\"id\"/>\n";
      for (const auto &array : arrays)
        {
          out << "      <PDataArray type=\"Float64\" Name=\"" << array.name << "\"";
          if (array.component.size() != 1)
            out << " NumberOfComponents=\"" << array.component.size() << "\"";
          out << "/>\n";
        }
      out << "    </PPointData>\n"
          << "    <PPoints>\n      <PDataArray type=\"Float64\" NumberOfComponents=\"3\"/>\n    </PPoints>\n";
      for (const auto &piece : pieces)
        out << "    <Piece Source=\"" << piece << "\"/>\n";
      out << "  </PUnstructuredGrid>\n</VTKFile>\n";
    }



    /**
     * The particles as deal.II patches (one vertex each) for its HDF5 and
     * XDMF writers: the data sets id and the output arrays (single precision,
     * as deal.II stores patch data).
     */
    class ParticlePatches : public DataOutInterface<0, dim>
    {
    public:
      /** The data sets of @p arrays; one patch per particle of @p columns (nullptr: none, for the XDMF index). */
      ParticlePatches(const std::vector<OutputArray> &arrays, const OutputColumns *columns = nullptr)
      {
        names.push_back("id");
        for (const auto &array : arrays)
          {
            if (array.is_vector)
              ranges.emplace_back(names.size(), names.size() + array.component.size() - 1, array.name,
                                  DataComponentInterpretation::component_is_part_of_vector);
            names.insert(names.end(), array.component.size(), array.name);
          }
        if (columns == nullptr)
          return;
        patches.resize(columns->ids.size());
        for (std::size_t i = 0; i < patches.size(); ++i)
          {
            auto &patch       = patches[i];
            patch.vertices[0] = Point<dim>(columns->points[3 * i], columns->points[3 * i + 1]);
            patch.patch_index = i;
            patch.data.reinit(names.size(), 1);
            patch.data(0, 0) = columns->ids[i];
            unsigned int row = 1;
            for (unsigned int a = 0; a < arrays.size(); ++a)
              {
                const std::size_t n_components = arrays[a].component.size();
                for (std::size_t c = 0; c < n_components; ++c)
                  patch.data(row++, 0) = columns->values[a][i * n_components + c];
              }
          }
      }

    private:
      const std::vector<DataOutBase::Patch<0, dim>> &
      get_patches() const override
      {
        return patches;
      }

      std::vector<std::string>
      get_dataset_names() const override
      {
        return names;
      }

      std::vector<
        std::tuple<unsigned int, unsigned int, std::string, DataComponentInterpretation::DataComponentInterpretation>>
      get_nonscalar_data_ranges() const override
      {
        return ranges;
      }

      std::vector<DataOutBase::Patch<0, dim>> patches;
      std::vector<std::string>                names;
      std::vector<
        std::tuple<unsigned int, unsigned int, std::string, DataComponentInterpretation::DataComponentInterpretation>>
        ranges;
    };
  } // namespace



  std::string
  ParticleSystem::write_output(const std::string &directory, const unsigned int counter,
                               const bool internal_fields) const
  {
    const auto fields  = impl->layout.output_fields(internal_fields);
    const auto arrays  = output_arrays(fields, true);
    const auto columns = collect(*impl->handler, fields, arrays);

    // solution-NNNNN.R.vtu per rank and solution-NNNNN.pvtu, each written
    // under a temporary name and renamed, so a file is complete or absent
    const unsigned int rank    = Utilities::MPI::this_mpi_process(impl->communicator);
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(impl->communicator);
    const std::string  base    = "solution-" + Utilities::int_to_string(counter, 5);
    {
      const std::string name = directory + "/" + base + "." + Utilities::int_to_string(rank) + ".vtu";
      {
        std::ofstream file(name + ".tmp", std::ios::binary);
        write_vtu_piece(file, columns, arrays);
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
          write_pvtu_record(file, arrays, pieces);
          AssertThrow(file.good(), ExcMessage("Could not write " + pvtu));
        }
        std::filesystem::rename(directory + "/" + pvtu + ".tmp", directory + "/" + pvtu);
      }
    return pvtu;
  }



  std::string
  ParticleSystem::write_hdf5(const std::string &directory, const unsigned int counter, const bool internal_fields) const
  {
    const auto                 fields = impl->layout.output_fields(internal_fields);
    const auto                 arrays = output_arrays(fields, false);
    const auto                 data   = collect(*impl->handler, fields, arrays);
    ParticlePatches            out(arrays, &data);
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
  ParticleSystem::write_xdmf(const std::string &file, const std::vector<std::pair<double, std::string>> &records,
                             const bool internal_fields) const
  {
    // the entries are rebuilt from the records (so that a resumed run can
    // rewrite the index): one point "cell" per particle, the data sets as
    // DataOutFilter writes them (vectors with 3 components)
    const auto             arrays = output_arrays(impl->layout.output_fields(internal_fields), false);
    const std::uint64_t    n      = impl->expected_global;
    std::vector<XDMFEntry> entries;
    for (const auto &record : records)
      {
        XDMFEntry entry(record.second, record.second, record.first, n, n, 0, dim);
        entry.add_attribute("id", 1);
        for (const auto &array : arrays)
          entry.add_attribute(array.name, array.is_vector ? 3 : 1);
        entries.push_back(entry);
      }
    ParticlePatches out(arrays);
    out.write_xdmf_file(entries, file + ".tmp", MPI_COMM_SELF);
    std::filesystem::rename(file + ".tmp", file);
  }
} // namespace veisph
