// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/utilities.h>

#include <veisph/io/statistics_table.h>

#include <filesystem>
#include <iomanip>

namespace veisph
{
  StatisticsTable::StatisticsTable(const MPI_Comm comm)
    : communicator(comm)
    , is_root(dealii::Utilities::MPI::this_mpi_process(comm) == 0)
  {}



  void
  StatisticsTable::add_column(const std::string &name, const unsigned int digits, const std::function<double()> &value)
  {
    columns.push_back({name, digits, value});
  }



  void
  StatisticsTable::add_integer_column(const std::string &name, const std::function<double()> &value)
  {
    columns.push_back({name, 0, value});
  }



  void
  StatisticsTable::create(const std::string &name)
  {
    if (!is_root)
      return;
    file_name = name;
    file.open(name);
    for (unsigned int c = 0; c < columns.size(); ++c)
      file << (c == 0 ? "" : ",") << columns[c].name;
    file << "\n";
    file.flush();
  }



  void
  StatisticsTable::append(const std::string &name)
  {
    if (!is_root)
      return;
    file_name = name;
    file.open(name, std::ios::app);
  }



  void
  StatisticsTable::write_row()
  {
    std::vector<double> values(columns.size());
    for (unsigned int c = 0; c < columns.size(); ++c)
      values[c] = columns[c].value();
    if (!is_root)
      return;
    for (unsigned int c = 0; c < columns.size(); ++c)
      {
        if (c > 0)
          file << ',';
        if (columns[c].digits == 0)
          file << static_cast<unsigned long long>(values[c]);
        else
          file << std::setprecision(columns[c].digits) << values[c];
      }
    file << '\n';
    file.flush();
  }



  std::uintmax_t
  StatisticsTable::bytes()
  {
    file.flush();
    return std::filesystem::file_size(file_name);
  }
} // namespace veisph
