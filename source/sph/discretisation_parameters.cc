// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>

#include <veisph/core/input_error.h>
#include <veisph/sph/discretisation_parameters.h>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    /** 'Least-squares weight': "kernel" (false) or "kernel gradient" (true). */
    const Selection<bool> gradient_weight_names{{"kernel", false}, {"kernel gradient", true}};
  } // namespace



  void
  DiscretisationParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Discretisation");
    {
      prm.declare_entry("Particle spacing", "0.0333333333333333", Patterns::Double(0),
                        "Initial lattice spacing dx; particle volume dx^2. Must divide every periodic length.");
      prm.declare_entry("Smoothing length ratio", "1.3", Patterns::Double(0), "h / dx.");
      prm.declare_entry("Kernel", "quintic", Patterns::Selection(Kernel::type_names.pattern()),
                        "Smoothing kernel: quintic spline (support 3h, the reference's) or Wendland C2 (support 2h).");
      prm.declare_entry("Laplacian", "consistent", Patterns::Selection(operators::laplacian_names.pattern()),
                        "Discrete Laplacian of the viscous term: 'morris' (the "
                        "reference's regularised form, biased) or 'consistent' (weighted least-squares, exact for "
                        "quadratic fields).");
      prm.declare_entry("Pressure Laplacian", "morris",
                        Patterns::Selection(operators::laplacian_names.pattern() + "|same"),
                        "Discrete Laplacian of the pressure Poisson equation: 'morris' (symmetric, keeps the "
                        "projection energy-stable), 'consistent', or 'same' as the viscous 'Laplacian'.");
      prm.declare_entry(
        "Least-squares weight", "kernel", Patterns::Selection(gradient_weight_names.pattern()),
        "Weights of the consistent Laplacian's least-squares fit: 'kernel', W(r), or 'kernel "
        "gradient', -V W'(r)/r, which the pairs store already, so that no kernel is evaluated "
        "again (Oldroyd-B channel at dx = 1/30: corrections 1.01 -> 0.65 us per particle-step; "
        "mean L2 error 5.34e-3 -> 5.42e-3; Newtonian Poiseuille errors about 20% larger, both "
        "second order; prm/poiseuille.prm uses it). Needs 'Laplacian = consistent'. doc/performance.md, "
        "'Corrections'.");
      prm.declare_entry("Morris regulariser", "0.01", Patterns::Double(0),
                        "eta in L_ij = -2 r.G/(r^2 + eta h^2) of the Morris Laplacian (0.01 in the reference).");
      prm.declare_entry("Wall curvature correction", "true", Patterns::Bool(),
                        "Give wall mirrors the quadratic extension of the tangential velocity, with the wall "
                        "curvature nu u_nn = dp/dt - f_t from the no-slip momentum balance, instead of the plain odd "
                        "reflection u_m = 2 U_w - u (the reference's, which implies zero curvature at the wall).");
      prm.declare_entry("Pair weight precision", "double", Patterns::Selection(single_precision_names.pattern()),
                        "Storage of the per-pair kernel and Laplacian weights (formed and summed in double "
                        "either way): 'single' stores 12 instead of 20 bytes per neighbour pair (about 350-550 "
                        "bytes per particle less). A step changes at the 1e-7 level, long runs from a lattice "
                        "drift further, runs on different numbers of ranks agree only to about 1e-6 instead of "
                        "round-off, and the PPE may need more iterations (doc/design.md).");
      prm.declare_entry("Cell width factor", "0", Patterns::Integer(0),
                        "Background cell width in units of dx (0: the smallest that covers the kernel support "
                        "and divides every periodic length).");
    }
    prm.leave_subsection();
  }



  void
  DiscretisationParameters::parse(ParameterHandler &prm, const std::string &source)
  {
    prm.enter_subsection("Discretisation");
    particle_spacing           = prm.get_double("Particle spacing");
    smoothing_length_ratio     = prm.get_double("Smoothing length ratio");
    kernel                     = Kernel::type_names.parse(prm.get("Kernel"));
    laplacian                  = operators::laplacian_names.parse(prm.get("Laplacian"));
    const std::string pressure = prm.get("Pressure Laplacian");
    pressure_laplacian         = pressure == "same" ? laplacian : operators::laplacian_names.parse(pressure);
    morris_regulariser         = prm.get_double("Morris regulariser");
    gradient_weight            = gradient_weight_names.parse(prm.get("Least-squares weight"));
    cell_width_factor          = prm.get_integer("Cell width factor");
    wall_curvature_correction  = prm.get_bool("Wall curvature correction");
    single_precision_weights   = single_precision_names.parse(prm.get("Pair weight precision"));
    prm.leave_subsection();
    require_positive(particle_spacing, source, "Discretisation", "Particle spacing");
    if (pressure_laplacian == operators::LaplacianType::consistent && laplacian != operators::LaplacianType::consistent)
      input_error(source, "Discretisation", "Pressure Laplacian",
                  "'consistent' needs 'Laplacian = consistent' (the PPE then uses the viscous term's weights)");
    if (gradient_weight && laplacian != operators::LaplacianType::consistent)
      input_error(source, "Discretisation", "Least-squares weight",
                  "'kernel gradient' weights the consistent Laplacian's fit; it needs 'Laplacian = consistent'");
    if (!(smoothing_length_ratio >= 0.5 && smoothing_length_ratio <= 4))
      input_error(source, "Discretisation", "Smoothing length ratio", "must lie in [0.5, 4]");
  }
} // namespace veisph
