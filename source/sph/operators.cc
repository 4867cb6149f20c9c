// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/exceptions.h>

#include <veisph/sph/operators.h>

#include <algorithm>
#include <cmath>

namespace veisph
{
  namespace operators
  {
    const Selection<LaplacianType> laplacian_names{{"morris", LaplacianType::morris},
                                                   {"consistent", LaplacianType::consistent}};



    namespace
    {
      /** g += du (x) gc, the velocity gradient's term of one pair (g_ac += du_a gc_c). */
      inline void
      add_outer_product(Matrix2 &g, const Vector2 &du, const Vector2 &gc)
      {
        for (unsigned int a = 0; a < dim; ++a)
          for (unsigned int c = 0; c < dim; ++c)
            g[a][c] += du[a] * gc[c];
      }



      /**
       * Solve the symmetric 5x5 system M s = e by Cholesky. Returns false if M
       * is not (numerically) positive definite.
       */
      bool
      solve_spd5(double M[5][5], const double e[5], double s[5])
      {
        double Lc[5][5] = {};
        for (unsigned int i = 0; i < 5; ++i)
          for (unsigned int j = 0; j <= i; ++j)
            {
              double sum = M[i][j];
              for (unsigned int k = 0; k < j; ++k)
                sum -= Lc[i][k] * Lc[j][k];
              if (i == j)
                {
                  if (sum <= 1e-10 * M[i][i])
                    return false;
                  Lc[i][i] = std::sqrt(sum);
                }
              else
                Lc[i][j] = sum / Lc[j][j];
            }
        double y[5];
        for (unsigned int i = 0; i < 5; ++i)
          {
            double sum = e[i];
            for (unsigned int k = 0; k < i; ++k)
              sum -= Lc[i][k] * y[k];
            y[i] = sum / Lc[i][i];
          }
        for (int i = 4; i >= 0; --i)
          {
            double sum = y[i];
            for (unsigned int k = i + 1; k < 5; ++k)
              sum -= Lc[k][i] * s[k];
            s[i] = sum / Lc[i][i];
          }
        return true;
      }
    } // namespace



    namespace
    {
      /**
       * Storage for the weights: released when they are applied to a field
       * (8 bytes per pair saved), otherwise grown to the pair count plus a
       * margin, not by std::vector's doubling.
       */
      void
      prepare_weight_storage(NeighbourList &nl, const bool fused, std::vector<Vector2> *laplacian_of_field,
                             std::vector<Matrix2> *gradient_of_field)
      {
        const unsigned int n = nl.n_particles();
        if (fused)
          {
            Assert(laplacian_of_field != nullptr,
                   dealii::ExcMessage("compute_corrections(): no output for the Laplacian"));
            nl.L.release();
            laplacian_of_field->resize(n);
            if (gradient_of_field != nullptr)
              gradient_of_field->resize(n);
          }
        else if (nl.L.capacity() < nl.n_pairs())
          {
            nl.L.release();
            nl.L.reserve(nl.n_pairs() + nl.n_pairs() / 32);
          }
        if (!fused)
          nl.L.resize(nl.n_pairs());
      }

      /** B = M^{-1} of the Bonet-Lok moments M = [[m00, m01], [m10, m11]], the identity if M is singular. */
      inline Matrix2
      invert_bonet_lok(const double m00, const double m01, const double m10, const double m11)
      {
        const double det = m00 * m11 - m01 * m10;
        Matrix2      B;
        if (std::abs(det) > 1e-12)
          {
            B[0][0] = m11 / det;
            B[0][1] = -m01 / det;
            B[1][0] = -m10 / det;
            B[1][1] = m00 / det;
          }
        else
          B = identity_matrix();
        return B;
      }

      /**
       * The consistent Laplacian of particle @p i from its least-squares
       * matrix @p M (lower triangle) and, applied to a field, its moments:
       * the weights L[k] of its pairs [b, e), or (@p fused) the Laplacian
       * @p lap of the field. Returns false if M is singular (a degenerate
       * neighbourhood).
       */
      inline bool
      consistent_laplacian(const NeighbourList &nl, const unsigned int i, const std::size_t b, const std::size_t e,
                           double M[5][5], const double moments[5][2], const bool fused, const double inv_h, double *L,
                           Vector2 &lap)
      {
        for (unsigned int p = 0; p < 5; ++p)
          for (unsigned int q = p + 1; q < 5; ++q)
            M[p][q] = M[q][p];
        const double sel[5] = {0, 0, 1, 0, 1};
        double       s[5];
        if (!solve_spd5(M, sel, s))
          return false;
        const double scale = inv_h * inv_h;
        if (fused)
          for (unsigned int p = 0; p < 5; ++p)
            {
              lap[0] += scale * s[p] * moments[p][0];
              lap[1] += scale * s[p] * moments[p][1];
            }
        else
          for (std::size_t k = b; k < e; ++k)
            {
              const Vector2 r  = nl.offset(i, k);
              const double  zx = -r[0] * inv_h, zy = -r[1] * inv_h;
              const double  dots = s[0] * zx + s[1] * zy + s[2] * 0.5 * zx * zx + s[3] * zx * zy + s[4] * 0.5 * zy * zy;
              L[k]               = scale * L[k] * dots;
            }
        return true;
      }
    } // namespace



    unsigned int
    compute_corrections(NeighbourList &nl, const LaplacianType laplacian, const double h,
                        const double morris_regulariser, const std::vector<Vector2> *field,
                        std::vector<Vector2> *laplacian_of_field, std::vector<Matrix2> *gradient_of_field,
                        const bool gradient_weight)
    {
      const unsigned int n = nl.n_particles();
      // the weights of a row are formed in a scratch row (double precision)
      // and go into NeighbourList::L; with a field to apply them to, the
      // row holds only the least-squares weights W (the sums below)
      const bool  fused   = field != nullptr;
      std::size_t longest = 0;
      for (unsigned int i = 0; i < n; ++i)
        longest = std::max(longest, nl.start[i + 1] - nl.start[i]);
      std::vector<double> scratch(longest);
      prepare_weight_storage(nl, fused, laplacian_of_field, gradient_of_field);
      unsigned int n_fallback    = 0;
      const double eta_h2        = morris_regulariser * h * h;
      const double inv_h         = 1.0 / h;
      const bool   consistent    = laplacian == LaplacianType::consistent;
      const bool   with_gradient = fused && gradient_of_field != nullptr;
      for (unsigned int i = 0; i < n; ++i)
        {
          const std::size_t b = nl.start[i], e = nl.start[i + 1];
          double           *L = scratch.data() - b; // L[k] for k in [b, e)
          // Bonet-Lok: M = -sum G (x) r ; B = M^{-1}. In the same pass, for
          // the consistent Laplacian, the weighted least-squares matrix in
          // scaled offsets z = (x_j - x_i)/h: phi_j - phi_i ~ d . theta,
          // d = (zx, zy, zx^2/2, zx zy, zy^2/2), weights w (kept in L until
          // the Laplacian weights replace them). Applied to a field (fused),
          // everything is formed in this one pass over the pairs: with
          // L_k = w_k (s . d_k)/h^2 and s = M^{-1} (0, 0, 1, 0, 1),
          // sum_k L_k du_k = s . (sum_k w_k d_k du_k)/h^2, so only the
          // moments b = sum_k w_k d_k (x) du_k are summed; and the velocity
          // gradient sum_k du_k (x) B G_k = H B^T with H = sum_k du_k (x) G_k.
          double        m00 = 0, m01 = 0, m10 = 0, m11 = 0;
          double        M[5][5]       = {};
          double        moments[5][2] = {};
          Matrix2       H;
          Vector2       morris_sum;
          const Vector2 fi = fused ? (*field)[i] : Vector2();
          // the least-squares weights W(r) first, in a loop of their own: the
          // kernel call would make the accumulators below spill around it
          if (consistent && !gradient_weight)
            for (std::size_t k = b; k < e; ++k)
              L[k] = nl.kernel_value(nl.offset(i, k));
          for (std::size_t k = b; k < e; ++k)
            {
              const Vector2 r = nl.offset(i, k);
              const Vector2 G = nl.dW[k] * r;
              m00 -= G[0] * r[0];
              m01 -= G[0] * r[1];
              m10 -= G[1] * r[0];
              m11 -= G[1] * r[1];
              const Vector2 du = fused ? Vector2((*field)[nl.neighbour[k]] - fi) : Vector2();
              if (with_gradient)
                add_outer_product(H, du, G);
              if (consistent)
                {
                  const double zx = -r[0] * inv_h, zy = -r[1] * inv_h;
                  const double d[5] = {zx, zy, 0.5 * zx * zx, zx * zy, 0.5 * zy * zy};
                  // (dW = V W'(r)/r <= 0 is stored; W(r) is evaluated again)
                  const double w = gradient_weight ? -double(nl.dW[k]) : L[k];
                  if (!fused)
                    L[k] = w;
                  for (unsigned int p = 0; p < 5; ++p)
                    {
                      const double wd = w * d[p];
                      for (unsigned int q = 0; q <= p; ++q)
                        M[p][q] += wd * d[q];
                      if (fused)
                        {
                          moments[p][0] += wd * du[0];
                          moments[p][1] += wd * du[1];
                        }
                    }
                }
              else if (fused)
                morris_sum += morris_weight(nl, i, k, eta_h2) * du;
            }
          const Matrix2 B    = invert_bonet_lok(m00, m01, m10, m11);
          nl.B[i]            = B;
          bool    use_morris = !consistent;
          Vector2 lap;
          if (consistent && !consistent_laplacian(nl, i, b, e, M, moments, fused, inv_h, L, lap))
            {
              // degenerate neighbourhood: the Morris form
              use_morris = true;
              ++n_fallback;
              if (fused)
                for (std::size_t k = b; k < e; ++k)
                  morris_sum += morris_weight(nl, i, k, eta_h2) * ((*field)[nl.neighbour[k]] - fi);
            }
          if (fused)
            {
              (*laplacian_of_field)[i] = use_morris ? morris_sum : lap;
              if (with_gradient)
                {
                  // g_ac = sum_e H_ae B_ce
                  Matrix2 g;
                  for (unsigned int a = 0; a < dim; ++a)
                    for (unsigned int c = 0; c < dim; ++c)
                      g[a][c] = H[a][0] * B[c][0] + H[a][1] * B[c][1];
                  (*gradient_of_field)[i] = g;
                }
            }
          else
            {
              if (use_morris)
                for (std::size_t k = b; k < e; ++k)
                  L[k] = morris_weight(nl, i, k, eta_h2);
              for (std::size_t k = b; k < e; ++k)
                nl.L.set(k, L[k]);
            }
        }
      return n_fallback;
    }



    void
    gradient(const NeighbourList &nl, const std::vector<double> &phi, std::vector<Vector2> &grad)
    {
      const unsigned int n = nl.n_particles();
      grad.resize(n);
      for (unsigned int i = 0; i < n; ++i)
        {
          const Matrix2 &B = nl.B[i];
          Vector2        g;
          for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
            g += (phi[nl.neighbour[k]] - phi[i]) * (B * nl.gradient(i, k));
          grad[i] = g;
        }
    }



    void
    divergence(const NeighbourList &nl, const std::vector<Vector2> &u, std::vector<double> &div)
    {
      const unsigned int n = nl.n_particles();
      div.resize(n);
      for (unsigned int i = 0; i < n; ++i)
        {
          const Matrix2 &B = nl.B[i];
          double         s = 0;
          for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
            s += (u[nl.neighbour[k]] - u[i]) * (B * nl.gradient(i, k));
          div[i] = s;
        }
    }



    void
    velocity_gradient(const NeighbourList &nl, const std::vector<Vector2> &u, std::vector<Matrix2> &grad)
    {
      const unsigned int n = nl.n_particles();
      grad.resize(n);
      for (unsigned int i = 0; i < n; ++i)
        {
          const Matrix2 &B = nl.B[i];
          Matrix2        g;
          for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
            {
              const Vector2 du = u[nl.neighbour[k]] - u[i];
              const Vector2 gc = B * nl.gradient(i, k);
              add_outer_product(g, du, gc);
            }
          grad[i] = g;
        }
    }



    void
    tensor_divergence(const NeighbourList &nl, const std::vector<Matrix2> &tau, std::vector<Vector2> &div)
    {
      const unsigned int n = nl.n_particles();
      div.resize(n);
      for (unsigned int i = 0; i < n; ++i)
        {
          const Matrix2 &B = nl.B[i];
          Vector2        s;
          for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
            s += (tau[nl.neighbour[k]] - tau[i]) * (B * nl.gradient(i, k));
          div[i] = s;
        }
    }



    void
    tensor_divergence_and_component_gradients(const NeighbourList &nl, const std::vector<Matrix2> &tau,
                                              std::vector<Vector2> &div, double *grad, const std::size_t stride)
    {
      const unsigned int n = nl.n_particles();
      div.resize(n);
      for (unsigned int i = 0; i < n; ++i)
        {
          const Matrix2         &B = nl.B[i];
          Vector2                s;
          std::array<Vector2, 4> g;
          for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
            {
              const Vector2 gc = B * nl.gradient(i, k);
              const Matrix2 dt = tau[nl.neighbour[k]] - tau[i];
              s += dt * gc;
              for (unsigned int q = 0; q < 4; ++q)
                g[q] += dt[q / 2][q % 2] * gc;
            }
          div[i]      = s;
          double *out = grad + std::size_t(i) * stride;
          for (unsigned int q = 0; q < 4; ++q)
            {
              out[2 * q]     = g[q][0];
              out[2 * q + 1] = g[q][1];
            }
        }
    }



    void
    laplacian(const NeighbourList &nl, const std::vector<double> &phi, std::vector<double> &lap)
    {
      const unsigned int n = nl.n_particles();
      lap.resize(n);
      for (unsigned int i = 0; i < n; ++i)
        {
          double s = 0;
          for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
            s += nl.L[k] * (phi[nl.neighbour[k]] - phi[i]);
          lap[i] = s;
        }
    }



    void
    laplacian(const NeighbourList &nl, const std::vector<Vector2> &u, std::vector<Vector2> &lap)
    {
      const unsigned int n = nl.n_particles();
      lap.resize(n);
      for (unsigned int i = 0; i < n; ++i)
        {
          Vector2 s;
          for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
            s += nl.L[k] * (u[nl.neighbour[k]] - u[i]);
          lap[i] = s;
        }
    }



    void
    laplacian_and_velocity_gradient(const NeighbourList &nl, const std::vector<Vector2> &u, std::vector<Vector2> &lap,
                                    std::vector<Matrix2> &grad)
    {
      const unsigned int n = nl.n_particles();
      lap.resize(n);
      grad.resize(n);
      for (unsigned int i = 0; i < n; ++i)
        {
          const Matrix2 &B = nl.B[i];
          Vector2        s;
          Matrix2        g;
          for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
            {
              const Vector2 du = u[nl.neighbour[k]] - u[i];
              s += nl.L[k] * du;
              const Vector2 gc = B * nl.gradient(i, k);
              add_outer_product(g, du, gc);
            }
          lap[i]  = s;
          grad[i] = g;
        }
    }
  } // namespace operators
} // namespace veisph
