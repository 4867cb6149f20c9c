// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/exceptions.h>

#include <veisph/boundary/candidates.h>

#include <algorithm>

namespace veisph
{
  void
  CandidateSet::reset(const std::vector<Point2> &real_positions, const std::vector<unsigned int> &global_ids,
                      const unsigned int n_local_particles)
  {
    n_local = n_local_particles;
    n_real  = real_positions.size();
    Assert(global_ids.size() == n_real, dealii::ExcInternalError());
    position = real_positions;
    source.resize(n_real);
    kind.assign(n_real, CandidateKind::real);
    base_kind.assign(n_real, CandidateKind::real);
    velocity_map.assign(n_real, identity_matrix());
    velocity_offset.assign(n_real, Vector2());
    pressure_offset.assign(n_real, 0.0);
    normal.assign(n_real, Vector2());
    shift.assign(n_real, Vector2());
    key.resize(n_real);
    for (unsigned int i = 0; i < n_real; ++i)
      {
        source[i] = i;
        key[i]    = static_cast<std::uint64_t>(global_ids[i]) << 20;
      }
  }



  bool
  CandidateSet::owned_bounding_box(const double margin, Point2 &lo, Point2 &hi) const
  {
    if (n_local == 0)
      return false;
    lo = hi = position[0];
    for (unsigned int i = 1; i < n_local; ++i)
      for (unsigned int d = 0; d < dim; ++d)
        {
          lo[d] = std::min(lo[d], position[i][d]);
          hi[d] = std::max(hi[d], position[i][d]);
        }
    for (unsigned int d = 0; d < dim; ++d)
      {
        lo[d] -= margin;
        hi[d] += margin;
      }
    return true;
  }



  void
  CandidateSet::add_derived(const unsigned int parent, const Point2 &x, const CandidateKind k, const Matrix2 &map,
                            const Vector2 &offset, const double dp, const Vector2 &n, const unsigned int code)
  {
    position.push_back(x);
    source.push_back(source[parent]);
    kind.push_back(k);
    base_kind.push_back(k == CandidateKind::periodic_image ? base_kind[parent] : k);
    // compose: u_new = map (M_p u + b_p) + offset
    velocity_map.push_back(map * velocity_map[parent]);
    velocity_offset.push_back(map * velocity_offset[parent] + offset);
    pressure_offset.push_back(pressure_offset[parent] + dp);
    normal.push_back(k == CandidateKind::periodic_image ? normal[parent] : n);
    shift.push_back(k == CandidateKind::periodic_image ? Vector2(shift[parent] + (x - position[parent])) :
                                                         shift[parent]);
    // key = global id (32 bits) | mirror code (16 bits) | image code (4 bits):
    // mirrors are made from real particles, images from reals or mirrors.
    if (k == CandidateKind::periodic_image)
      {
        Assert(code < 16 && (key[parent] & 15u) == 0, dealii::ExcInternalError());
        key.push_back(key[parent] | code);
      }
    else
      {
        Assert(code < (1u << 16) && (key[parent] & ((1u << 20) - 1)) == 0, dealii::ExcInternalError());
        key.push_back(key[parent] | (static_cast<std::uint64_t>(code) << 4));
      }
  }



  void
  CandidateSet::expand_velocity(const std::vector<Vector2> &real_values, std::vector<Vector2> &values) const
  {
    values.resize(size());
    for (unsigned int c = 0; c < n_real; ++c)
      values[c] = real_values[c];
    for (unsigned int c = n_real; c < size(); ++c)
      values[c] = velocity_map[c] * real_values[source[c]] + velocity_offset[c];
  }



  void
  CandidateSet::expand_pressure(const std::vector<double> &real_values, std::vector<double> &values) const
  {
    values.resize(size());
    for (unsigned int c = 0; c < n_real; ++c)
      values[c] = real_values[c];
    for (unsigned int c = n_real; c < size(); ++c)
      values[c] = real_values[source[c]] + pressure_offset[c];
  }



  void
  CandidateSet::expand_stress(const std::vector<Matrix2> &real_values, std::vector<Matrix2> &values) const
  {
    values.resize(size());
    for (unsigned int c = 0; c < size(); ++c)
      {
        const Matrix2 &tau = real_values[source[c]];
        switch (base_kind[c])
          {
            case CandidateKind::wall_mirror:
            case CandidateKind::circle_mirror:
              {
                const Vector2 &n = normal[c];
                const Vector2  t({-n[1], n[0]});
                Matrix2        Q; // columns n and t
                Q[0][0]   = n[0];
                Q[1][0]   = n[1];
                Q[0][1]   = t[0];
                Q[1][1]   = t[1];
                Matrix2 T = transpose(Q) * tau * Q;
                T[0][0]   = -T[0][0];
                T[0][1]   = -T[0][1];
                values[c] = Q * T * transpose(Q);
                break;
              }
            case CandidateKind::corner_mirror:
              values[c] = -tau;
              break;
            default:
              values[c] = tau;
          }
      }
  }



  void
  CandidateSet::expand_even(const std::vector<double> &real_values, std::vector<double> &values) const
  {
    values.resize(size());
    for (unsigned int c = 0; c < size(); ++c)
      values[c] = real_values[source[c]];
  }
  void
  CandidateSet::expand_tensor_reflected(const std::vector<Matrix2> &real_values, std::vector<Matrix2> &values) const
  {
    values.resize(size());
    for (unsigned int c = 0; c < size(); ++c)
      {
        const Matrix2 &T = real_values[source[c]];
        if (base_kind[c] == CandidateKind::wall_mirror || base_kind[c] == CandidateKind::circle_mirror)
          {
            const Vector2 &n = normal[c];
            Matrix2        R = identity_matrix();
            for (unsigned int a = 0; a < dim; ++a)
              for (unsigned int b = 0; b < dim; ++b)
                R[a][b] -= 2 * n[a] * n[b];
            values[c] = R * T * R;
          }
        else
          values[c] = T;
      }
  }
} // namespace veisph
