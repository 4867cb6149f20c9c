// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_core_files_h
#define veisph_core_files_h

#include <string>

namespace veisph
{
  /** Write @p text to @p file atomically (a temporary name, then a rename): the file is complete or absent. */
  void
  write_atomically(const std::string &file, const std::string &text);
} // namespace veisph

#endif
