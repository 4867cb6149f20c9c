// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/exceptions.h>

#include <veisph/core/files.h>

#include <filesystem>
#include <fstream>

namespace veisph
{
  void
  write_atomically(const std::string &file, const std::string &text)
  {
    const std::string tmp = file + ".tmp";
    {
      std::ofstream out(tmp);
      out << text;
      AssertThrow(out.good(), dealii::ExcMessage("Could not write " + tmp));
    }
    std::filesystem::rename(tmp, file);
  }
} // namespace veisph
