// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors
//
// Helpers of the constitutive-model tests (constitutive_01, conformation_01): Table I of the VEISPH
// description written out again independently of the library, symmetric 2x2 matrices as plain numbers, the
// model cases the tests use, and the formatting of results.

#ifndef veisph_tests_constitutive_common_h
#define veisph_tests_constitutive_common_h

#include <veisph/rheology/conformation.h>
#include <veisph/rheology/constitutive_model.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

using namespace veisph;

namespace
{
  using Type = ConstitutiveModel::Type;

  inline std::string
  sci(const double x, const int digits = 1)
  {
    std::ostringstream s;
    s << std::scientific << std::setprecision(digits) << x;
    return s.str();
  }

  inline std::string
  fix(const double x, const int digits = 6)
  {
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << x;
    return s.str();
  }

  /** "ok" if err < tol (and err is a number), else FAILED with the measured value. */
  inline std::string
  verdict(const double err, const double tol)
  {
    if (err < tol)
      return "ok";
    return "FAILED (" + sci(err, 2) + ")";
  }

  inline std::string
  verdict(const bool good)
  {
    return good ? "ok" : "FAILED";
  }

  /** The test's own symmetric 2x2 matrix, independent of deal.II's tensors. */
  struct Sym
  {
    double xx, xy, yy;
  };

  inline Sym
  to_sym(const SymmetricMatrix2 &A)
  {
    return {A[0][0], A[0][1], A[1][1]};
  }

  SymmetricMatrix2
  to_tensor(const Sym &a)
  {
    SymmetricMatrix2 A;
    A[0][0] = a.xx;
    A[0][1] = a.xy;
    A[1][1] = a.yy;
    return A;
  }

  inline double
  max_abs_difference(const Sym &a, const Sym &b)
  {
    return std::max({std::abs(a.xx - b.xx), std::abs(a.xy - b.xy), std::abs(a.yy - b.yy)});
  }

  inline double
  max_abs(const Sym &a)
  {
    return std::max({std::abs(a.xx), std::abs(a.xy), std::abs(a.yy)});
  }

  inline std::string
  print(const Sym &a, const int digits = 6)
  {
    return "[" + fix(a.xx, digits) + ", " + fix(a.xy, digits) + ", " + fix(a.yy, digits) + "]";
  }

  /** Parameters of one model for this test. */
  struct ModelCase
  {
    Type   type;
    double L2, epsilon, alpha;
  };

  /** Table I of the VEISPH description, written out component by component. */
  inline Sym
  table_strain(const ModelCase &m, const Sym &a)
  {
    const double T = a.xx + a.yy;
    switch (m.type)
      {
        case Type::newtonian:
          return {0, 0, 0};
        case Type::fene_p:
          {
            const double f = 1.0 / (1.0 - T / m.L2);
            return {f * a.xx - 1.0, f * a.xy, f * a.yy - 1.0};
          }
        case Type::fene_cr:
          {
            const double f = 1.0 / (1.0 - T / m.L2);
            return {f * (a.xx - 1.0), f * a.xy, f * (a.yy - 1.0)};
          }
        default:
          return {a.xx - 1.0, a.xy, a.yy - 1.0};
      }
  }

  inline Sym
  table_relaxation(const ModelCase &m, const Sym &a)
  {
    const double T = a.xx + a.yy;
    switch (m.type)
      {
        case Type::newtonian:
          return {0, 0, 0};
        case Type::oldroyd_b:
          return {a.xx - 1.0, a.xy, a.yy - 1.0};
        case Type::fene_p:
        case Type::fene_cr:
          return table_strain(m, a);
        case Type::linear_ptt:
          {
            const double f = 1.0 + m.epsilon * (T - 2.0);
            return {f * (a.xx - 1.0), f * a.xy, f * (a.yy - 1.0)};
          }
        case Type::exponential_ptt:
          {
            const double f = std::exp(m.epsilon * (T - 2.0));
            return {f * (a.xx - 1.0), f * a.xy, f * (a.yy - 1.0)};
          }
        case Type::giesekus:
          {
            const double al = m.alpha;
            // A^2 = [[xx^2 + xy^2, xy (xx + yy)], [., yy^2 + xy^2]]
            return {al * (a.xx * a.xx + a.xy * a.xy) + (1 - 2 * al) * a.xx - (1 - al),
                    al * a.xy * (a.xx + a.yy) + (1 - 2 * al) * a.xy,
                    al * (a.yy * a.yy + a.xy * a.xy) + (1 - 2 * al) * a.yy - (1 - al)};
          }
      }
    return {0, 0, 0};
  }

  /** L A + A L^T for L = [[l00, l01], [l10, l11]]. */
  inline Sym
  upper_convected(const Matrix2 &L, const Sym &a)
  {
    return {2 * (L[0][0] * a.xx + L[0][1] * a.xy), L[0][0] * a.xy + L[0][1] * a.yy + L[1][0] * a.xx + L[1][1] * a.xy,
            2 * (L[1][0] * a.xy + L[1][1] * a.yy)};
  }

  inline ConstitutiveModel
  make(const ModelCase &m)
  {
    return ConstitutiveModel(m.type, m.L2, m.epsilon, m.alpha);
  }

  inline std::string
  describe(const ModelCase &m)
  {
    std::string s = ConstitutiveModel::name(m.type);
    if (m.type == Type::fene_p || m.type == Type::fene_cr)
      s += " (L^2 = " + (m.L2 >= 1e4 ? sci(m.L2, 0) : fix(m.L2, 0)) + ")";
    if (m.type == Type::linear_ptt || m.type == Type::exponential_ptt)
      s += " (epsilon = " + (m.epsilon > 0 && m.epsilon < 1e-3 ? sci(m.epsilon, 0) : fix(m.epsilon, 2)) + ")";
    if (m.type == Type::giesekus)
      s += " (alpha = " + (m.alpha < 1e-3 ? sci(m.alpha, 0) : fix(m.alpha, 2)) + ")";
    return s;
  }

  Matrix2
  matrix(const double a00, const double a01, const double a10, const double a11)
  {
    Matrix2 L;
    L[0][0] = a00;
    L[0][1] = a01;
    L[1][0] = a10;
    L[1][1] = a11;
    return L;
  }

  /** R(theta) diag(l0, l1) R(theta)^T. */
  inline Sym
  rotated(const double l0, const double l1, const double theta)
  {
    const double c = std::cos(theta), s = std::sin(theta);
    return {l0 * c * c + l1 * s * s, (l0 - l1) * c * s, l0 * s * s + l1 * c * c};
  }

  inline bool
  throws_with(const std::function<void()> &f, const std::string &needle)
  {
    try
      {
        f();
      }
    catch (const std::exception &e)
      {
        // deal.II breaks the message into lines: compare with whitespace runs collapsed to one space
        std::string message;
        for (const char c : std::string(e.what()))
          if (!std::isspace(static_cast<unsigned char>(c)))
            message += c;
          else if (!message.empty() && message.back() != ' ')
            message += ' ';
        return message.find(needle) != std::string::npos;
      }
    return false;
  }

  const std::vector<ModelCase> table_models = {{Type::newtonian, 0, 0, 0},     {Type::oldroyd_b, 0, 0, 0},
                                               {Type::fene_p, 20, 0, 0},       {Type::fene_cr, 20, 0, 0},
                                               {Type::linear_ptt, 0, 0.25, 0}, {Type::exponential_ptt, 0, 0.25, 0},
                                               {Type::giesekus, 0, 0, 0.2}};

  const std::vector<ModelCase> viscoelastic_models = {
    {Type::oldroyd_b, 0, 0, 0},          {Type::fene_p, 50, 0, 0},
    {Type::fene_cr, 50, 0, 0},           {Type::linear_ptt, 0, 0.25, 0},
    {Type::exponential_ptt, 0, 0.25, 0}, {Type::giesekus, 0, 0, 0.2}};
} // namespace

#endif
