// SPDX-License-Identifier: LGPL-2.1-or-later
// Checks kernels (shape, normalisation, lattice partition of unity) and SPH operators on hand-built candidate sets:
// corrected gradient/divergence exact for linear fields (interior, next to channel walls, perturbed), consistent
// Laplacian exact for quadratics and of order 2, Morris Laplacian's constant bias and its 1/dx error when perturbed.

#include <veisph/boundary/candidates.h>
#include <veisph/boundary/geometry.h>
#include <veisph/boundary/mirrors.h>
#include <veisph/sph/kernel.h>
#include <veisph/sph/neighbour_list.h>
#include <veisph/sph/operators.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace veisph;

namespace
{
  constexpr double pi = 3.14159265358979323846;

  using LaplacianType = operators::LaplacianType;

  std::string
  sci(const double x, const int digits = 2)
  {
    std::ostringstream s;
    s << std::scientific << std::setprecision(digits) << x;
    return s.str();
  }

  /** "ok" if err < tol, else FAILED with the measured value (so the check can fail under numdiff). */
  std::string
  verdict(const double err, const double tol)
  {
    if (err < tol)
      return "ok";
    return "FAILED (" + sci(err) + ")";
  }

  std::function<double(const Point2 &, const double)>
  constant_speed(const double v)
  {
    return [v](const Point2 &, const double) { return v; };
  }

  /** [0,1]^2 with walls at y = 0 (patch 1, speed u_bottom) and y = 1 (patch 3), periodic in x. */
  Geometry
  channel(const double u_bottom, const double u_top)
  {
    return Geometry({Point2(0, 0), Point2(1, 0), Point2(1, 1), Point2(0, 1)},
                    {PatchType::wall, PatchType::periodic, PatchType::wall, PatchType::periodic}, {0, 4, 0, 2},
                    {constant_speed(u_bottom), constant_speed(0), constant_speed(u_top), constant_speed(0)}, {},
                    "test");
  }

  /** Doubly periodic [0,1]^2. */
  Geometry
  periodic_box()
  {
    return Geometry({Point2(0, 0), Point2(1, 0), Point2(1, 1), Point2(0, 1)},
                    {PatchType::periodic, PatchType::periodic, PatchType::periodic, PatchType::periodic}, {3, 4, 1, 2},
                    {constant_speed(0), constant_speed(0), constant_speed(0), constant_speed(0)}, {}, "test");
  }

  struct Cloud
  {
    double                    dx = 0;
    std::vector<Point2>       x;
    std::vector<unsigned int> id;
  };

  /**
   * Lattice (i+1/2, j+1/2) dx on [0,1]^2, n = 1/dx points per direction, each point moved by
   * perturbation * dx * (uniform in [-1,1]) per component (fixed seed; raw mt19937 output so that the
   * numbers do not depend on the standard library's distributions).
   */
  Cloud
  lattice(const unsigned int n, const double perturbation = 0, const unsigned int seed = 2026)
  {
    Cloud c;
    c.dx = 1.0 / n;
    std::mt19937 generator(seed);
    auto         uniform = [&]() { return 2.0 * (generator() / 4294967296.0) - 1.0; };
    for (unsigned int j = 0; j < n; ++j)
      for (unsigned int i = 0; i < n; ++i)
        {
          Point2 p((i + 0.5) * c.dx, (j + 0.5) * c.dx);
          if (perturbation > 0)
            {
              const double a = uniform(), b = uniform();
              p[0] += perturbation * c.dx * a;
              p[1] += perturbation * c.dx * b;
            }
          c.x.push_back(p);
          c.id.push_back(i + n * j);
        }
    return c;
  }

  /** Candidates, neighbour lists and corrections for a cloud; mirrors and images if a geometry is given. */
  struct Discretisation
  {
    Discretisation(const Cloud &cloud, const Geometry *geometry, const Kernel::Type type, const LaplacianType laplacian,
                   const Vector2 &force = Vector2(), const double h_over_dx = 1.3)
      : kernel(type, h_over_dx * cloud.dx)
      , h(h_over_dx * cloud.dx)
    {
      const double        support = kernel.support_radius();
      std::vector<Point2> x       = cloud.x;
      if (geometry != nullptr)
        for (auto &p : x)
          geometry->wrap(p);
      candidates.reset(x, cloud.id, x.size());
      if (geometry != nullptr)
        {
          mirrors::add_mirrors(
            *geometry, support, 0.0, [force](const Point2 &) { return force; }, candidates);
          Point2 lo = x[0], hi = x[0];
          for (const auto &p : x)
            for (unsigned int d = 0; d < dim; ++d)
              {
                lo[d] = std::min(lo[d], p[d]);
                hi[d] = std::max(hi[d], p[d]);
              }
          for (unsigned int d = 0; d < dim; ++d)
            {
              lo[d] -= support;
              hi[d] += support;
            }
          mirrors::add_periodic_images(*geometry, lo, hi, candidates);
        }
      neighbours.build(candidates, kernel, cloud.dx * cloud.dx);
      n_fallback = operators::compute_corrections(neighbours, laplacian, h, 0.01);
    }

    /** A scalar field evaluated at every candidate's own position. */
    std::vector<double>
    sample(const std::function<double(const Point2 &)> &f) const
    {
      std::vector<double> v(candidates.size());
      for (unsigned int c = 0; c < candidates.size(); ++c)
        v[c] = f(candidates.position[c]);
      return v;
    }

    std::vector<Vector2>
    sample_vector(const std::function<Vector2(const Point2 &)> &f) const
    {
      std::vector<Vector2> v(candidates.size());
      for (unsigned int c = 0; c < candidates.size(); ++c)
        v[c] = f(candidates.position[c]);
      return v;
    }

    /** Owned particle i has its whole support inside [0,1]^2 shrunk by margin. */
    bool
    interior(const unsigned int i, const double margin = 0) const
    {
      const Point2 &p = candidates.position[i];
      const double  m = kernel.support_radius() + margin;
      return p[0] >= m && p[0] <= 1 - m && p[1] >= m && p[1] <= 1 - m;
    }

    Kernel        kernel;
    double        h;
    CandidateSet  candidates;
    NeighbourList neighbours;
    unsigned int  n_fallback = 0;
  };

  // linear test fields and their exact derivatives
  double
  phi_linear(const Point2 &p)
  {
    return 0.4 + 0.7 * p[0] - 1.3 * p[1];
  }
  const Vector2 grad_phi_linear({0.7, -1.3});

  Vector2
  u_linear(const Point2 &p)
  {
    return Vector2({1.0 + 2.0 * p[0] - 3.0 * p[1], -0.5 + 0.4 * p[0] + 0.9 * p[1]});
  }
  Matrix2
  grad_u_linear()
  {
    Matrix2 g;
    g[0][0] = 2.0;
    g[0][1] = -3.0;
    g[1][0] = 0.4;
    g[1][1] = 0.9;
    return g;
  }

  // a general quadratic, Laplacian 2 * 1.5 + 2 * 2.5 = 8
  double
  phi_quadratic(const Point2 &p)
  {
    return 1.0 + 0.3 * p[0] - 0.2 * p[1] + 1.5 * p[0] * p[0] - 0.8 * p[0] * p[1] + 2.5 * p[1] * p[1];
  }
  constexpr double lap_phi_quadratic = 8.0;

  /**
   * Max errors of gradient, divergence and velocity gradient of the linear fields over the owned
   * particles selected by @p use.
   */
  struct LinearErrors
  {
    double       grad = 0, div = 0, grad_u = 0;
    unsigned int n = 0;
  };

  LinearErrors
  linear_errors(const Discretisation &d, const std::function<bool(unsigned int)> &use)
  {
    const auto           phi = d.sample(phi_linear);
    const auto           u   = d.sample_vector(u_linear);
    std::vector<Vector2> grad;
    std::vector<double>  div;
    std::vector<Matrix2> gu;
    operators::gradient(d.neighbours, phi, grad);
    operators::divergence(d.neighbours, u, div);
    operators::velocity_gradient(d.neighbours, u, gu);
    const Matrix2 G = grad_u_linear();
    LinearErrors  e;
    for (unsigned int i = 0; i < d.neighbours.n_particles(); ++i)
      if (use(i))
        {
          ++e.n;
          e.grad   = std::max(e.grad, (grad[i] - grad_phi_linear).norm());
          e.div    = std::max(e.div, std::abs(div[i] - (G[0][0] + G[1][1])));
          e.grad_u = std::max(e.grad_u, (gu[i] - G).norm());
        }
    return e;
  }

  void
  print_linear(const std::string &what, const LinearErrors &e)
  {
    std::cout << what << " (" << e.n << " particles): gradient " << verdict(e.grad, 1e-10) << ", divergence "
              << verdict(e.div, 1e-10) << ", velocity gradient " << verdict(e.grad_u, 1e-10) << std::endl;
  }

  /** Max |lap phi - exact| over the selected owned particles, for phi evaluated at candidate positions. */
  double
  laplacian_error(const Discretisation &d, const std::function<double(const Point2 &)> &phi,
                  const std::function<double(const Point2 &)> &exact, const std::function<bool(unsigned int)> &use,
                  unsigned int *n_used = nullptr)
  {
    const auto          v = d.sample(phi);
    std::vector<double> lap;
    operators::laplacian(d.neighbours, v, lap);
    double       e = 0;
    unsigned int n = 0;
    for (unsigned int i = 0; i < d.neighbours.n_particles(); ++i)
      if (use(i))
        {
          ++n;
          e = std::max(e, std::abs(lap[i] - exact(d.candidates.position[i])));
        }
    if (n_used != nullptr)
      *n_used = n;
    return e;
  }



  void
  test_kernels()
  {
    std::cout << "* Kernels" << std::endl;
    for (const Kernel::Type type : {Kernel::Type::quintic, Kernel::Type::wendland_c2})
      {
        const std::string name = type == Kernel::Type::quintic ? "quintic" : "wendland c2";
        const double      h    = 0.13;
        const Kernel      kernel(type, h);
        const double      support = kernel.support_radius();

        // shape on a fine sample of [0, 1.5 support]: W >= 0, W non-increasing, dW/dr <= 0, both zero
        // at and beyond the support, dW/dr the derivative of W (central differences)
        const unsigned int n_sample           = 30000;
        const double       W0                 = kernel.value(0);
        double             max_positive_slope = 0, max_beyond = 0, max_fd = 0, max_increase = 0, min_value = 0;
        double             max_combined = 0;
        for (unsigned int s = 0; s <= n_sample; ++s)
          {
            const double r = 1.5 * support * s / n_sample;
            const double W = kernel.value(r), dW = kernel.derivative(r);
            double       W2, dW2;
            kernel.value_and_derivative(r, W2, dW2);
            max_combined       = std::max({max_combined, std::abs(W2 - W) / W0, std::abs(dW2 - dW) * h / W0});
            min_value          = std::min(min_value, W);
            max_positive_slope = std::max(max_positive_slope, dW);
            if (r >= support)
              max_beyond = std::max({max_beyond, std::abs(W), std::abs(dW)});
            if (s > 0)
              max_increase = std::max(max_increase, W - kernel.value(1.5 * support * (s - 1) / n_sample));
            const double eps = 1e-6 * h;
            if (r > eps)
              {
                const double fd = (kernel.value(r + eps) - kernel.value(r - eps)) / (2 * eps);
                max_fd          = std::max(max_fd, std::abs(fd - dW) * h / W0);
              }
          }
        // normalisation: int_0^support 2 pi r W(r) dr by composite Simpson (breakpoints on the grid)
        const unsigned int n_int    = 6000;
        const double       dr       = support / n_int;
        double             integral = 0;
        for (unsigned int s = 0; s <= n_int; ++s)
          {
            const double r      = s * dr;
            const double weight = (s == 0 || s == n_int) ? 1 : (s % 2 == 1 ? 4 : 2);
            integral += weight * 2 * pi * r * kernel.value(r);
          }
        integral *= dr / 3;

        std::cout << name << ": support/h = " << std::fixed << std::setprecision(1) << support / h
                  << ", integral of W = " << std::setprecision(6) << integral << std::defaultfloat << std::endl;
        std::cout << name << ": W >= 0 " << verdict(-min_value, 1e-14 * W0) << ", W non-increasing "
                  << verdict(max_increase, 1e-12 * W0) << ", dW/dr <= 0 " << verdict(max_positive_slope, 1e-12 * W0 / h)
                  << ", W = dW/dr = 0 beyond support " << verdict(max_beyond, 1e-12 * W0)
                  << ", dW/dr matches finite differences " << verdict(max_fd, 1e-6)
                  << ", value_and_derivative matches value and derivative " << verdict(max_combined, 1e-13)
                  << std::endl;

        // partition of unity sum_j V W_ij + V W(0) at interior particles of a lattice, h = 1.3 dx (and,
        // for the Wendland kernel, whose support 2h holds few neighbours, also h = 2 dx)
        const std::vector<double> ratios = type == Kernel::Type::quintic ? std::vector<double>{1.3} :
                                                                           std::vector<double>{1.3, 2.0};
        for (const double ratio : ratios)
          {
            const Cloud          cloud = lattice(40);
            const Discretisation d(cloud, nullptr, type, LaplacianType::consistent, Vector2(), ratio);
            const double         V       = cloud.dx * cloud.dx;
            double               max_dev = 0, mean = 0;
            unsigned int         n = 0;
            for (unsigned int i = 0; i < d.neighbours.n_particles(); ++i)
              if (d.interior(i))
                {
                  double sum = V * d.kernel.value(0);
                  for (std::size_t k = d.neighbours.start[i]; k < d.neighbours.start[i + 1]; ++k)
                    sum += V * d.neighbours.kernel_value(i, k);
                  max_dev = std::max(max_dev, std::abs(sum - 1));
                  mean += sum;
                  ++n;
                }
            mean /= n;
            const double tolerance = type == Kernel::Type::quintic ? 1e-4 : (ratio < 1.5 ? 2e-2 : 2e-3);
            std::cout << name << ", h = " << std::fixed << std::setprecision(1) << ratio
                      << " dx: lattice sum V W + V W(0) at " << n << " interior particles = " << std::setprecision(6)
                      << mean << std::defaultfloat << ", max |sum - 1| = " << sci(max_dev) << " < " << sci(tolerance, 0)
                      << " " << verdict(max_dev, tolerance) << std::endl;
          }
      }
  }



  void
  test_linear_exactness()
  {
    std::cout << "* Corrected gradient and divergence of linear fields" << std::endl;
    const Vector2 force({1.0, -2.0});
    {
      const Cloud          cloud = lattice(20);
      const Discretisation d(cloud, nullptr, Kernel::Type::quintic, LaplacianType::consistent);
      print_linear("lattice, interior", linear_errors(d, [&](unsigned int i) { return d.interior(i); }));
      print_linear("lattice, all particles without mirrors", linear_errors(d, [](unsigned int) { return true; }));
    }
    {
      const Geometry       g     = channel(0.5, 0);
      const Cloud          cloud = lattice(20);
      const Discretisation d(cloud, &g, Kernel::Type::quintic, LaplacianType::consistent, force);
      const double         s = d.kernel.support_radius();
      print_linear("channel lattice, particles within one support of a wall", linear_errors(d, [&](unsigned int i) {
                     const double y = d.candidates.position[i][1];
                     return y <= s || y >= 1 - s;
                   }));

      // the mirror maps themselves: plane Couette u = (0.5 (1 - y), 0) (bottom wall at 0.5, top at rest)
      // and the hydrostatic p = -2 y for the force (1, -2) continue linearly into the mirrors, so the
      // fields expanded from the real particles are differentiated exactly next to the walls
      std::vector<Vector2> u_real(d.candidates.n_real);
      std::vector<double>  p_real(d.candidates.n_real);
      for (unsigned int c = 0; c < d.candidates.n_real; ++c)
        {
          u_real[c] = Vector2({0.5 * (1 - d.candidates.position[c][1]), 0});
          p_real[c] = -2 * d.candidates.position[c][1];
        }
      std::vector<Vector2> u, grad_p, lap_u;
      std::vector<double>  p, div;
      std::vector<Matrix2> grad_u;
      d.candidates.expand_velocity(u_real, u);
      d.candidates.expand_pressure(p_real, p);
      operators::velocity_gradient(d.neighbours, u, grad_u);
      operators::divergence(d.neighbours, u, div);
      operators::gradient(d.neighbours, p, grad_p);
      operators::laplacian(d.neighbours, u, lap_u);
      Matrix2 exact_grad_u;
      exact_grad_u[0][1] = -0.5;
      double e_gu = 0, e_div = 0, e_gp = 0, e_lap = 0;
      for (unsigned int i = 0; i < d.neighbours.n_particles(); ++i)
        {
          e_gu  = std::max(e_gu, (grad_u[i] - exact_grad_u).norm());
          e_div = std::max(e_div, std::abs(div[i]));
          e_gp  = std::max(e_gp, (grad_p[i] - Vector2({0, -2})).norm());
          e_lap = std::max(e_lap, lap_u[i].norm());
        }
      std::cout << "channel, fields through the mirror maps (all particles): Couette velocity gradient "
                << verdict(e_gu, 1e-10) << ", divergence " << verdict(e_div, 1e-10) << ", consistent Laplacian "
                << verdict(e_lap, 1e-9) << "; hydrostatic pressure gradient " << verdict(e_gp, 1e-10) << std::endl;
    }
    {
      const Cloud          cloud = lattice(20, 0.2);
      const Discretisation d(cloud, nullptr, Kernel::Type::quintic, LaplacianType::consistent);
      print_linear("perturbed lattice, all particles without mirrors",
                   linear_errors(d, [](unsigned int) { return true; }));
    }
    {
      const Geometry       g     = channel(0.5, 0);
      const Cloud          cloud = lattice(20, 0.2);
      const Discretisation d(cloud, &g, Kernel::Type::quintic, LaplacianType::consistent, force);
      print_linear("perturbed channel lattice with mirrors, all particles",
                   linear_errors(d, [](unsigned int) { return true; }));
    }
  }



  void
  test_consistent_laplacian()
  {
    std::cout << "* Consistent Laplacian" << std::endl;
    const auto exact = [](const Point2 &) { return lap_phi_quadratic; };
    for (const double perturbation : {0.0, 0.2})
      {
        const std::string    what  = perturbation > 0 ? "perturbed lattice" : "lattice";
        const Cloud          cloud = lattice(20, perturbation);
        const Discretisation d(cloud, nullptr, Kernel::Type::quintic, LaplacianType::consistent);
        unsigned int         n = 0;
        const double         e = laplacian_error(
                  d, phi_quadratic, exact, [&](unsigned int i) { return d.interior(i, cloud.dx); }, &n);
        std::cout << what << ", interior (" << n << " particles): quadratic " << verdict(e, 1e-10)
                  << ", fallbacks to Morris " << d.n_fallback << std::endl;

        const Geometry       g = channel(0.5, 0);
        const Discretisation dc(cloud, &g, Kernel::Type::quintic, LaplacianType::consistent);
        const double         ec = laplacian_error(
                  dc, phi_quadratic, exact, [](unsigned int) { return true; }, &n);
        std::cout << "channel " << what << " with mirrors, all (" << n << " particles): quadratic "
                  << verdict(ec, 1e-10) << ", fallbacks to Morris " << dc.n_fallback << std::endl;
      }

    // convergence on sin(2 pi x) sin(2 pi y) in the doubly periodic unit box
    const Geometry g   = periodic_box();
    const auto     phi = [](const Point2 &p) { return std::sin(2 * pi * p[0]) * std::sin(2 * pi * p[1]); };
    const auto lap = [](const Point2 &p) { return -8 * pi * pi * std::sin(2 * pi * p[0]) * std::sin(2 * pi * p[1]); };
    double     previous = 0;
    for (const unsigned int n : {20u, 40u, 80u})
      {
        const Cloud          cloud = lattice(n);
        const Discretisation d(cloud, &g, Kernel::Type::quintic, LaplacianType::consistent);
        const double         e = laplacian_error(d, phi, lap, [](unsigned int) { return true; });
        std::cout << "periodic sin sin, dx = 1/" << n << ": max error " << sci(e)
                  << " (relative to 8 pi^2: " << sci(e / (8 * pi * pi)) << ")";
        if (previous > 0)
          std::cout << ", observed order " << std::fixed << std::setprecision(1) << std::log2(previous / e)
                    << std::defaultfloat;
        std::cout << std::endl;
        previous = e;
      }
  }



  void
  test_morris_laplacian()
  {
    std::cout << "* Morris Laplacian (regulariser 0.01, h = 1.3 dx)" << std::endl;
    const auto phi = [](const Point2 &p) { return p[0] * p[0] + p[1] * p[1]; };
    for (const unsigned int n : {20u, 40u, 80u})
      {
        const Cloud          cloud = lattice(n);
        const Discretisation d(cloud, nullptr, Kernel::Type::quintic, LaplacianType::morris);
        const auto           v = d.sample(phi);
        std::vector<double>  lap;
        operators::laplacian(d.neighbours, v, lap);
        double       lo = std::numeric_limits<double>::max(), hi = -lo;
        unsigned int m = 0;
        for (unsigned int i = 0; i < d.neighbours.n_particles(); ++i)
          if (d.interior(i))
            {
              lo = std::min(lo, lap[i]);
              hi = std::max(hi, lap[i]);
              ++m;
            }
        std::cout << "x^2 + y^2, dx = 1/" << n << ", " << m
                  << " interior particles: relative bias (lap - 4)/4 = " << sci(0.5 * (lo + hi) / 4 - 1)
                  << ", spread over particles " << verdict((hi - lo) / 4, 1e-8) << std::endl;
      }

    // On a perturbed lattice the consistent Laplacian stays exact, while Morris' form is not even exact for
    // linear fields (sum_j L_ij (x_j - x_i) != 0): its error grows like |grad phi| 0.2 dx / h^2 ~ 1/dx.
    std::cout << "* Both Laplacians on a perturbed lattice (0.2 dx), interior particles" << std::endl;
    for (const unsigned int n : {20u, 40u, 80u})
      for (const LaplacianType type : {LaplacianType::morris, LaplacianType::consistent})
        {
          const Cloud          cloud = lattice(n, 0.2);
          const Discretisation d(cloud, nullptr, Kernel::Type::quintic, type);
          const auto           use = [&](unsigned int i) { return d.interior(i, cloud.dx); };
          unsigned int         m   = 0;
          const double         eq  = laplacian_error(
                     d, phi, [](const Point2 &) { return 4.0; }, use, &m);
          const double el = laplacian_error(
            d, [](const Point2 &p) { return p[0]; }, [](const Point2 &) { return 0.0; }, use);
          std::cout << (type == LaplacianType::morris ? "morris    " : "consistent") << " dx = 1/" << n << " (" << m
                    << " particles): x^2 + y^2 max |lap - 4|/4 = " << sci(eq / 4, 1)
                    << ", phi = x max |lap| = " << sci(el, 1);
          if (type == LaplacianType::consistent)
            std::cout << " " << verdict(std::max(eq, el), 1e-9);
          std::cout << std::endl;
        }
  }


  /**
   * compute_corrections() applied to a field (the fused path of the channels: one pass over the
   * pairs, the Laplacian from the least-squares moments, the gradient as H B^T) against the stored
   * weights applied by laplacian() and velocity_gradient(): the same to round-off.
   */
  void
  test_fused_corrections()
  {
    std::cout << "* Corrections applied to a field in the same pass, against the stored weights" << std::endl;
    const auto u = [](const Point2 &p) {
      return Vector2({std::sin(3 * p[0]) * std::cos(2 * p[1]) + p[1] * p[1], p[0] * p[0] - p[1] * p[1] * p[1]});
    };
    const Cloud    cloud = lattice(20, 0.2);
    const Geometry g     = channel(0.5, 0);
    for (const LaplacianType type : {LaplacianType::consistent, LaplacianType::morris})
      for (const bool gradient_weight : {false, true})
        {
          if (type == LaplacianType::morris && gradient_weight)
            continue;
          Discretisation d(cloud, &g, Kernel::Type::quintic, type);
          operators::compute_corrections(d.neighbours, type, d.h, 0.01, nullptr, nullptr, nullptr, gradient_weight);
          const std::vector<Vector2> field = d.sample_vector(u);
          std::vector<Vector2>       lap_stored, lap_fused;
          std::vector<Matrix2>       grad_stored, grad_fused;
          operators::laplacian(d.neighbours, field, lap_stored);
          operators::velocity_gradient(d.neighbours, field, grad_stored);
          operators::compute_corrections(d.neighbours, type, d.h, 0.01, &field, &lap_fused, &grad_fused,
                                         gradient_weight);
          // and without the gradient (a channel without the ALE term)
          std::vector<Vector2> lap_only;
          operators::compute_corrections(d.neighbours, type, d.h, 0.01, &field, &lap_only, nullptr, gradient_weight);
          double lap_scale = 0, lap_diff = 0, grad_scale = 0, grad_diff = 0;
          for (unsigned int i = 0; i < d.neighbours.n_particles(); ++i)
            {
              lap_scale = std::max(lap_scale, lap_stored[i].norm());
              lap_diff =
                std::max({lap_diff, (lap_fused[i] - lap_stored[i]).norm(), (lap_only[i] - lap_stored[i]).norm()});
              grad_scale = std::max(grad_scale, grad_stored[i].norm());
              grad_diff  = std::max(grad_diff, (grad_fused[i] - grad_stored[i]).norm());
            }
          std::cout << (type == LaplacianType::morris ? "morris" :
                        gradient_weight               ? "consistent, weights -V W'/r" :
                                                        "consistent, weights W")
                    << ", perturbed channel lattice with mirrors (" << d.neighbours.n_particles()
                    << " particles): Laplacian (with and without the gradient) " << verdict(lap_diff / lap_scale, 1e-12)
                    << ", velocity gradient " << verdict(grad_diff / grad_scale, 1e-12) << std::endl;
        }

    // particles on one line: every least-squares matrix is singular, so every particle falls back to
    // the Morris form (in the fused pass a second pass over its pairs)
    Cloud line;
    line.dx = 1.0 / 20;
    for (unsigned int i = 0; i < 20; ++i)
      {
        line.x.emplace_back((i + 0.5) * line.dx, 0.5);
        line.id.push_back(i);
      }
    Discretisation             d(line, nullptr, Kernel::Type::quintic, LaplacianType::consistent);
    const std::vector<Vector2> field = d.sample_vector(u);
    std::vector<Vector2>       lap_stored, lap_fused;
    operators::laplacian(d.neighbours, field, lap_stored);
    const unsigned int fused_fallbacks =
      operators::compute_corrections(d.neighbours, LaplacianType::consistent, d.h, 0.01, &field, &lap_fused, nullptr);
    double lap_scale = 0, lap_diff = 0;
    for (unsigned int i = 0; i < d.neighbours.n_particles(); ++i)
      {
        lap_scale = std::max(lap_scale, lap_stored[i].norm());
        lap_diff  = std::max(lap_diff, (lap_fused[i] - lap_stored[i]).norm());
      }
    std::cout << "consistent on a line of " << line.x.size() << " particles: fallbacks to Morris " << d.n_fallback
              << " stored, " << fused_fallbacks << " fused; Laplacian " << verdict(lap_diff / lap_scale, 1e-12)
              << std::endl;
  }
} // namespace



int
main()
{
  test_kernels();
  test_linear_exactness();
  test_consistent_laplacian();
  test_morris_laplacian();
  test_fused_corrections();
  return 0;
}
