// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_pressure_trilinos_forward_h
#define veisph_pressure_trilinos_forward_h

/**
 * @file Forward declaration of deal.II's Trilinos vector, so that headers
 * which only pass it by reference need not include the Trilinos headers.
 */
namespace dealii
{
  namespace TrilinosWrappers
  {
    namespace MPI
    {
      class Vector;
    }
  } // namespace TrilinosWrappers
} // namespace dealii

#endif
