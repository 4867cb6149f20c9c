// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_core_hash_h
#define veisph_core_hash_h

#include <cstdint>
#include <cstring>

namespace veisph
{
  /** One round of the splitmix64 finaliser: mixes the bits of @p z (for order-independent state hashes). */
  inline std::uint64_t
  hash_mix(std::uint64_t z)
  {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  /** The bit pattern of @p x, so that a hash tells apart values that differ in the last bit. */
  inline std::uint64_t
  hash_bits(const double x)
  {
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof(b));
    return b;
  }
} // namespace veisph

#endif
