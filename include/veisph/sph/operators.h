// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_sph_operators_h
#define veisph_sph_operators_h

#include <veisph/core/selection.h>
#include <veisph/sph/neighbour_list.h>

#include <array>
#include <string>
#include <vector>

namespace veisph
{
  /**
   * SPH operators on flat neighbour lists. Inputs are indexed by candidate
   * (the first n_local entries are the owned particles); outputs by owned
   * particle. All sums run over j in the neighbour list of i.
   */
  namespace operators
  {
    /** Which discrete Laplacian fills NeighbourList::L. */
    enum class LaplacianType
    {
      /**
       * Morris (1997) / Cummins-Rudman: L_ij = -2 (r.G)/(r^2 + eta h^2),
       * uncorrected; eta = 0.01 in the reference code.
       */
      morris,
      /**
       * Weighted least-squares Taylor fit of value, gradient and Hessian
       * (second-order consistent, exact for quadratic fields on any particle
       * arrangement with a non-degenerate neighbourhood), weights W_ij.
       */
      consistent
    };

    /** The Laplacian names of the case file: "morris", "consistent". */
    extern const Selection<LaplacianType> laplacian_names;

    /**
     * Bonet-Lok correction: B_i = (-sum_j G_ij (x) r_ij)^{-1} (stored in
     * NeighbourList::B), Gc_ij = B_i G_ij (formed by the operators below),
     * so that sum_j (phi_j - phi_i) Gc_ij is exact for linear phi. Also fills
     * the Laplacian weights L_ij, or, if @p field is given, applies them to
     * it at once (@p laplacian_of_field = <lap field>, as laplacian() would
     * give to round-off) and stores no weights (NeighbourList::L is
     * released: 8 bytes per pair saved when nothing else needs them); with
     * @p gradient_of_field as well, also velocity_gradient() of the field.
     * Applied to a field, the sums are formed in one pass over the pairs
     * (the consistent Laplacian from the least-squares moments
     * sum_j w_ij d_ij (x) (f_j - f_i), the gradient as
     * (sum_j (f_j - f_i) (x) G_ij) B_i^T; the weights W_ij, if used, are
     * evaluated in a loop of their own before it, and a Morris fallback
     * takes a second pass), so they are ordered differently from
     * laplacian() and velocity_gradient() and agree with them to round-off
     * (times the condition of the least-squares matrix). Returns the number of particles
     * whose consistent Laplacian fell back to the Morris form (degenerate
     * neighbourhood). The consistent Laplacian's least-squares weights are
     * W_ij, or with @p gradient_weight -V W'(r_ij)/r_ij, the stored
     * NeighbourList::dW (no kernel evaluation; the fit stays exact for
     * quadratic fields, its errors differ).
     */
    unsigned int
    compute_corrections(NeighbourList &nl, const LaplacianType laplacian, const double h,
                        const double morris_regulariser = 0.01, const std::vector<Vector2> *field = nullptr,
                        std::vector<Vector2> *laplacian_of_field = nullptr,
                        std::vector<Matrix2> *gradient_of_field = nullptr, const bool gradient_weight = false);

    /** Morris / Cummins-Rudman Laplacian weight -2 (r.G)/(r^2 + eta h^2) of pair @p k of particle @p i. */
    inline double
    morris_weight(const NeighbourList &nl, const unsigned int i, const std::size_t k, const double eta_h2)
    {
      const Vector2 r = nl.offset(i, k);
      return -2.0 * (r * (nl.dW[k] * r)) / (r.norm_square() + eta_h2);
    }

    /**
     * The Laplacian weight of a pair, either stored (e.g. NeighbourList::L)
     * or the Morris weight computed from the pair where it is needed (no
     * storage).
     */
    struct LaplacianWeights
    {
      /** Stored weights of every pair, or nullptr for Morris weights on the fly. */
      const PairWeights *stored = nullptr;
      /** eta h^2 of the Morris weights on the fly. */
      double morris_eta_h2 = 0;

      double
      operator()(const NeighbourList &nl, const unsigned int i, const std::size_t k) const
      {
        return stored != nullptr ? (*stored)[k] : morris_weight(nl, i, k, morris_eta_h2);
      }
    };

    /** <grad phi>_i = sum_j (phi_j - phi_i) Gc_ij. */
    void
    gradient(const NeighbourList &nl, const std::vector<double> &phi, std::vector<Vector2> &grad);

    /** <div u>_i = sum_j (u_j - u_i) . Gc_ij. */
    void
    divergence(const NeighbourList &nl, const std::vector<Vector2> &u, std::vector<double> &div);

    /** (<grad u>_i)_ab = sum_j (u_j - u_i)_a (Gc_ij)_b, i.e. d u_a / d x_b. */
    void
    velocity_gradient(const NeighbourList &nl, const std::vector<Vector2> &u, std::vector<Matrix2> &grad);

    /** Tensor divergence (<div tau>_i)_a = sum_j sum_b (tau_j - tau_i)_ab (Gc_ij)_b (second index contracted). */
    void
    tensor_divergence(const NeighbourList &nl, const std::vector<Matrix2> &tau, std::vector<Vector2> &div);

    /**
     * tensor_divergence() of a tensor field and, in the same pass over the
     * pairs, the corrected gradients of its four components (each bitwise
     * equal to gradient() of that component), written to
     * grad[i stride + 2 q + d] = d tau_q / d x_d, q = 2 a + b for tau_ab
     * (e.g. straight into a particle property array).
     */
    void
    tensor_divergence_and_component_gradients(const NeighbourList &nl, const std::vector<Matrix2> &tau,
                                              std::vector<Vector2> &div, double *grad, const std::size_t stride);

    /** <lap phi>_i = sum_j L_ij (phi_j - phi_i). */
    void
    laplacian(const NeighbourList &nl, const std::vector<double> &phi, std::vector<double> &lap);

    /** Vector Laplacian, component-wise. */
    void
    laplacian(const NeighbourList &nl, const std::vector<Vector2> &u, std::vector<Vector2> &lap);

    /**
     * laplacian() and velocity_gradient() of the same field in one pass over
     * the pairs (each result bitwise that of its own function): the
     * neighbour's value is gathered once for both.
     */
    void
    laplacian_and_velocity_gradient(const NeighbourList &nl, const std::vector<Vector2> &u, std::vector<Vector2> &lap,
                                    std::vector<Matrix2> &grad);
  } // namespace operators
} // namespace veisph

#endif
