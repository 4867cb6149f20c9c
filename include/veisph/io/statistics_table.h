// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_io_statistics_table_h
#define veisph_io_statistics_table_h

#include <deal.II/base/mpi.h>

#include <cstdint>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace veisph
{
  /**
   * statistics.csv: one row per step. The columns are declared by the
   * modules that know their values (the flow: step, time, kinetic energy,
   * ...; a viscoelastic scene: max tr A and the smallest eigenvalue of A),
   * each with a function that gives its value on every rank (it may be
   * collective) and the number of significant digits it is written with.
   * Rank 0 writes the file.
   */
  class StatisticsTable
  {
  public:
    explicit StatisticsTable(const MPI_Comm comm);

    /** Add a column written with @p digits significant digits. */
    void
    add_column(const std::string &name, const unsigned int digits, const std::function<double()> &value);

    /** Add a column of whole numbers. */
    void
    add_integer_column(const std::string &name, const std::function<double()> &value);

    /** Start @p file with the header row (rank 0). */
    void
    create(const std::string &file);

    /** Continue @p file, which holds the rows written so far (rank 0; after a resume). */
    void
    append(const std::string &file);

    /** Evaluate every column (on every rank: collective) and write the row (rank 0). */
    void
    write_row();

    /** Bytes written so far (rank 0; flushes the file), for a checkpoint. */
    std::uintmax_t
    bytes();

  private:
    struct Column
    {
      std::string name;
      /** Significant digits; 0: a whole number. */
      unsigned int            digits;
      std::function<double()> value;
    };

    MPI_Comm            communicator;
    bool                is_root;
    std::vector<Column> columns;
    std::string         file_name;
    std::ofstream       file;
  };
} // namespace veisph

#endif
