// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <deal.II/lac/vector.h>

#include <veisph/rheology/constitutive_model.h>
#include <veisph/sph/kernel.h>
#include <veisph/simulation/parameters.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    [[noreturn]] void
    input_error(const std::string &source, const std::string &subsection, const std::string &entry,
                const std::string &what)
    {
      throw dealii::ExcMessage("Invalid input in " + source + ", subsection '" + subsection + "', entry '" +
                               entry + "': " + what);
    }

    void
    require_positive(const double value, const std::string &source, const std::string &subsection,
                     const std::string &entry)
    {
      if (!(value > 0) || !std::isfinite(value))
        input_error(source, subsection, entry, "the value " + std::to_string(value) + " is not allowed; it must be > 0");
    }

    /** Check that @p expressions (separated by ';') parse as functions of x, y, t. */
    void
    check_expression(const std::string &expressions, const unsigned int n_components, const std::string &source,
                     const std::string &subsection, const std::string &entry, const std::string &which = "")
    {
      const auto parts = dealii::Utilities::split_string_list(expressions, ';');
      if (parts.size() != n_components)
        input_error(source, subsection, entry,
                    "expected " + std::to_string(n_components) + " expression(s) separated by ';', got " +
                      std::to_string(parts.size()) + " in <" + expressions + ">");
      try
        {
          dealii::FunctionParser<2> f(n_components);
          f.initialize("x,y,t", parts, std::map<std::string, double>{{"pi", M_PI}}, true);
          dealii::Vector<double> v(n_components);
          f.vector_value(dealii::Point<2>(0.123, 0.456), v);
        }
      catch (const std::exception &e)
        {
          input_error(source, subsection, entry,
                      "the expression <" + expressions + ">" + which + " does not parse as a function of x, y, t: " +
                        std::string(e.what()).substr(0, 300));
        }
    }
  } // namespace



  double
  Parameters::Physics::reynolds_number() const
  {
    return std::sqrt(rayleigh_number / prandtl_number);
  }



  double
  Parameters::Physics::weissenberg_number() const
  {
    return elasticity_number * reynolds_number();
  }



  void
  Parameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Time");
    {
      prm.declare_entry("End time", "1.0", Patterns::Double(0), "Simulated (dimensionless) time at which the run stops.");
      prm.declare_entry("CFL coefficient", "0.2", Patterns::Double(0),
                        "dt <= C h / max|u|. The reference code uses 0.4; veisph defaults to 0.2, because at 0.4 "
                        "Taylor-Green at dx = 1/50 (a CFL-limited step) developed a kinetic-energy burst.");
      prm.declare_entry("Viscous coefficient", "0.2", Patterns::Double(0),
                        "dt <= C h^2 / nu with the total kinematic viscosity nu = 1/Re.");
      prm.declare_entry("Force coefficient", "0.25", Patterns::Double(0), "dt <= C sqrt(h / max|f|).");
      prm.declare_entry("Maximum time step", "1.0", Patterns::Double(0), "Upper bound for dt.");
      prm.declare_entry("Maximum speed", "1e4", Patterns::Double(0),
                        "The run stops with a blow-up message (step and time named) when max|u| exceeds this "
                        "or is not finite; > 0.");
      prm.declare_entry("Elastic coefficient", "0.5", Patterns::Double(0),
                        "Viscoelastic scenes: dt <= C h / c_e with the elastic shear-wave speed "
                        "c_e = sqrt((1 - beta)/(Re Wi)).");
      prm.declare_entry("Maximum steps", "0", Patterns::Integer(0),
                        "Stop after this many steps (0: no limit; End time still applies).");
      prm.declare_entry("Scheme", "verlet", Patterns::Selection("euler|verlet"),
                        "Time stepping of the projection. 'euler': the reference's first-order step, the "
                        "pressure gradient of the end of the step (its energy loss per step is dt^2 |grad p|^2, "
                        "a first-order error in the decay of vortices). 'verlet': velocity Verlet, the mean of "
                        "the pressure gradients of the step's start and end, and positions predicted with the "
                        "start's acceleration f - grad p (same cost; the stored pressure gradient takes 16 B per "
                        "copy of the properties, about 50 B per particle; the first step of a run is an 'euler' "
                        "step; the default). doc/design.md, 'Velocity-Verlet projection'.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Discretisation");
    {
      prm.declare_entry("Particle spacing", "0.0333333333333333", Patterns::Double(0),
                        "Initial lattice spacing dx; particle volume dx^2. Must divide every periodic length.");
      prm.declare_entry("Smoothing length ratio", "1.3", Patterns::Double(0), "h / dx.");
      prm.declare_entry("Kernel", "quintic", Patterns::Selection(Kernel::pattern_names()),
                        "Smoothing kernel: quintic spline (support 3h, the reference's) or Wendland C2 (support 2h).");
      prm.declare_entry("Laplacian", "consistent", Patterns::Selection("morris|consistent"),
                        "Discrete Laplacian of the viscous term: 'morris' (the "
                        "reference's regularised form, biased) or 'consistent' (weighted least-squares, exact for "
                        "quadratic fields).");
      prm.declare_entry("Pressure Laplacian", "morris", Patterns::Selection("morris|consistent|same"),
                        "Discrete Laplacian of the pressure Poisson equation: 'morris' (symmetric, keeps the "
                        "projection energy-stable), 'consistent', or 'same' as the viscous 'Laplacian'.");
      prm.declare_entry("Least-squares weight", "kernel", Patterns::Selection("kernel|kernel gradient"),
                        "Weights of the consistent Laplacian's least-squares fit: 'kernel', W(r), or 'kernel "
                        "gradient', -V W'(r)/r, which the pairs store already, so that no kernel is evaluated "
                        "again (Oldroyd-B channel at dx = 1/30: corrections 1.01 -> 0.65 us per particle-step; "
                        "mean L2 error 5.34e-3 -> 5.42e-3; Newtonian Poiseuille errors about 20% larger, both "
                        "second order; prm/poiseuille.prm uses it). Needs 'Laplacian = consistent'. doc/performance.md, sections 9 and 10.");
      prm.declare_entry("Morris regulariser", "0.01", Patterns::Double(0),
                        "eta in L_ij = -2 r.G/(r^2 + eta h^2) of the Morris Laplacian (0.01 in the reference).");
      prm.declare_entry("Wall curvature correction", "true", Patterns::Bool(),
                        "Give wall mirrors the quadratic extension of the tangential velocity, with the wall "
                        "curvature nu u_nn = dp/dt - f_t from the no-slip momentum balance, instead of the plain odd "
                        "reflection u_m = 2 U_w - u (the reference's, which implies zero curvature at the wall).");
      prm.declare_entry("Pair weight precision", "double", Patterns::Selection("double|single"),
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

    prm.enter_subsection("Physics");
    {
      prm.declare_entry("Viscosity ratio", "1.0", Patterns::Double(0, 1), "beta = eta_s / eta_0.");
      prm.declare_entry("Prandtl number", "1.0", Patterns::Double(0), "Pr; Re = sqrt(Ra/Pr).");
      prm.declare_entry("Rayleigh number", "1.0", Patterns::Double(0), "Ra; Re = sqrt(Ra/Pr).");
      prm.declare_entry("Elasticity number", "0.0", Patterns::Double(0), "El; Wi = El Re.");
      prm.declare_entry("Constitutive model", "newtonian", Patterns::Selection(ConstitutiveModel::pattern_names()),
                        "Constitutive model (VEISPH description, Table I). A Newtonian scene uses the total "
                        "viscosity 1/Re and stores no conformation tensor.");
      prm.declare_entry("FENE L2", "100", Patterns::Double(0),
                        "Extensibility L^2 of FENE-P and FENE-CR; must be > 2 (tr A = 2 at rest in 2D).");
      prm.declare_entry("PTT epsilon", "0.25", Patterns::Double(0), "Nonlinearity epsilon >= 0 of the PTT models.");
      prm.declare_entry("Giesekus alpha", "0.1", Patterns::Double(0, 0.5), "Mobility alpha of Giesekus, 0 < alpha <= 0.5.");
      prm.declare_entry("EVSS alpha", "0", Patterns::Double(0),
                        "alpha_evss of the elasto-viscous stress splitting (VEISPH description, section III): "
                        "solvent viscosity (beta + alpha)/Re, polymer term div(tau_p - alpha Wi/(1-beta) (grad u + "
                        "grad u^T)). 0 switches it off.");
      prm.declare_entry("Mirror stress", "extrapolate", Patterns::Selection("extrapolate|copy|reflect"),
                        "Polymer stress of mirror particles: 'extrapolate' (Taylor extension of the source's stress "
                        "with its previous-step gradient; the constitutive equation takes no wall condition), "
                        "'copy' (the source's stress unchanged: zero normal gradient, no lagged gradient) or "
                        "'reflect' (the reference code's rule: normal row negated in the wall frame).");
      prm.declare_entry("Conformation formulation", "log", Patterns::Selection("log|plain"),
                        "Evolve the matrix logarithm of A (Fattal & Kupferman) or A itself (for comparison).");
      prm.declare_entry("Body force", "0; 0", Patterns::Anything(),
                        "Body force f = (f_x; f_y) as expressions of x, y and t (muparser syntax).");
      prm.declare_entry("ALE velocity correction", "true", Patterns::Bool(),
                        "Include the shifting correction u_s . grad u of the arbitrary Lagrangian-Eulerian "
                        "momentum equation (the reference code has it disabled). It corrects the velocity for the "
                        "shifting displacement: Taylor-Green KE-rate error +1.79% instead of +2.29% at dx = 1/50, "
                        "plane Couette late-time error 6e-7 instead of 6e-5 (doc/benchmarks.md).");
      prm.declare_entry("Conformation diffusivity", "0", Patterns::Double(0),
                        "Artificial diffusivity kappa of the conformation equation (of Psi = log A with the log "
                        "formulation, of A with the plain one): + kappa lap Psi, explicit, with Morris weights "
                        "(and the time-step limit dt <= C h^2 / kappa with Time/Viscous coefficient C); "
                        "mirrors and images copy their source (zero normal gradient at walls). A stabilisation "
                        "(Sureshkumar & Beris 1995) that changes the solution: 0 (the default) leaves the model "
                        "unchanged; doc/benchmarks.md measures its cost in the Oldroyd-B start-up.");
      prm.declare_entry("ALE conformation correction", "false", Patterns::Bool(),
                        "Include the shifting correction u_s . grad Psi of the conformation equation (of grad A "
                        "with the plain formulation): the conformation is carried to the shifted position (the "
                        "reference code has it disabled). Off by default: in the Oldroyd-B start-up it changed the "
                        "mean velocity error by +0.5% (dx = 1/30) and +1.8% (1/40), i.e. not measurably better "
                        "(doc/benchmarks.md).");
    }
    prm.leave_subsection();

    prm.enter_subsection("Initial conditions");
    {
      prm.declare_entry("Velocity", "0; 0", Patterns::Anything(), "Initial velocity (u; v) as expressions of x, y.");
      prm.declare_entry("Fluid region", "1", Patterns::Anything(),
                        "Lattice points where this expression of x, y is > 0 (and inside the geometry) are fluid.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Geometry");
    {
      prm.declare_entry("Nodes", "0,0 ; 1,0 ; 1,1 ; 0,1",
                        Patterns::List(Patterns::List(Patterns::Double(), 2, 2, ","), 0, Patterns::List::max_int_value, ";"),
                        "Boundary polygon nodes 'x,y ; x,y ; ...', counter-clockwise; patch k runs from node k to "
                        "node k+1 (the last patch closes the polygon).");
      prm.declare_entry("Patch types", "wall, periodic, wall, periodic",
                        Patterns::List(Patterns::Selection("wall|periodic|open")),
                        "Type of each patch: wall (mirror particles, no slip with the patch velocity), periodic "
                        "(with its partner), or open (reserved for free surfaces and inflow/outflow; not implemented "
                        "yet and rejected).");
      prm.declare_entry("Periodic partners", "0, 4, 0, 2", Patterns::List(Patterns::Integer(0)),
                        "For each patch, the number (1-based) of its periodic partner patch; 0 for non-periodic patches.");
      prm.declare_entry("Patch velocities", "0; 0; 0; 0", Patterns::Anything(),
                        "Tangential wall speed of each patch along its direction (from its start node to its end "
                        "node), as expressions of x, y, t separated by ';'.");
      prm.declare_entry("Circles", "", Patterns::List(Patterns::List(Patterns::Double(), 4, 4, ","), 0,
                                                       Patterns::List::max_int_value, ";"),
                        "Circles 'cx, cy, radius, omega ; ...': radius > 0 an obstacle, < 0 an outer boundary; omega > "
                        "0 rotates counter-clockwise (the reference code uses the opposite sign).");
    }
    prm.leave_subsection();

    prm.enter_subsection("Pressure solver");
    {
      prm.declare_entry("Tolerance", "1e-8", Patterns::Double(0), "Relative residual |Ap-b|/|b| to reach.");
      prm.declare_entry("Maximum iterations", "1000", Patterns::Integer(1), "BiCGStab iteration limit.");
      prm.declare_entry("Initial guess", "previous", Patterns::Selection("previous|zero|extrapolated"),
                        "Start BiCGStab from the previous step's pressure, from zero (the reference), or from the "
                        "linear extrapolation 2 p^n - p^(n-1) of the last two (particles then also store "
                        "p^(n-1)).");
      prm.declare_entry("On non-convergence", "stop", Patterns::Selection("stop|warn"),
                        "What a pressure solve that misses the tolerance does.");
      prm.declare_entry("Preconditioner", "jacobi", Patterns::Selection("jacobi|amg"),
                        "Preconditioner of BiCGStab: point Jacobi (the reference's choice) or Trilinos ML "
                        "algebraic multigrid.");
      prm.declare_entry("Operator", "matrix-free", Patterns::Selection("matrix-free|matrix"),
                        "How BiCGStab applies the PPE operator: straight from the neighbour list "
                        "('matrix-free', no sparse matrix with Jacobi) or as an assembled Trilinos sparse matrix "
                        "('matrix'). AMG always assembles the matrix for its hierarchy.");
      prm.declare_entry("Operator precision", "double", Patterns::Selection("double|single"),
                        "Storage of the matrix-free operator's pair weights: 'single' keeps a float copy for the "
                        "PPE only (vectors, sums and the diagonal stay double; the diagonal is the negated sum of "
                        "the rounded weights, so the constant null space is kept). The product streams 8 instead "
                        "of 12 bytes per pair; the operator is perturbed at the 1e-7 level per weight "
                        "(doc/design.md, 'The PPE operator's weights in single precision'). Needs 'Operator = "
                        "matrix-free'.");
      prm.declare_entry("Method", "bicgstab", Patterns::Selection("bicgstab|cg"),
                        "Krylov method: BiCGStab (any operator), or conjugate gradients, which need a symmetric "
                        "operator: the Morris pressure Laplacian with walls, periodic pairs and corners only "
                        "(their mirrors are reflections and translations), no circles, no open patches, "
                        "Jacobi and 'Null space = mean'. One operator product per iteration instead of two.");
      prm.declare_entry("Null space", "mean", Patterns::Selection("mean|pin"),
                        "Without open patches the pressure is fixed only up to a constant. 'mean': the constant "
                        "mode gets a finite eigenvalue (a rank-one term sigma mean(p) in every operator product), "
                        "which keeps the system as well conditioned as the rest of its spectrum and spreads the "
                        "incompatible part of the right-hand side evenly (3x fewer BiCGStab iterations than 'pin'); "
                        "'pin': one particle's pressure is fixed, which puts that part at the pinned particle "
                        "(always used with AMG, whose coarse levels need a regular matrix). Either way the output "
                        "pressure is zero at the particle with the smallest id.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Shifting");
    {
      prm.declare_entry("Enable", "true", Patterns::Bool(), "Fickian particle shifting (Lind et al. 2012).");
      prm.declare_entry("Coefficient", "0.25", Patterns::Double(0), "D = C h^2 in dr = -D grad C.");
      prm.declare_entry("Tensile coefficient", "0.25", Patterns::Double(0), "R in 1 + R (W/W(dx))^n.");
      prm.declare_entry("Tensile exponent", "4", Patterns::Double(0), "n in 1 + R (W/W(dx))^n.");
      prm.declare_entry("Maximum shift", "0.1", Patterns::Double(0), "Limit of |dr| in units of h.");
      prm.declare_entry("Diffusion", "fixed", Patterns::Selection("fixed|advective"),
                        "Shifting diffusivity D in dr = -D grad C: 'fixed', D = C h^2 every step ('Coefficient'; "
                        "Lind et al. 2012, the reference code), or 'advective', D = C h^2 min(1, dt / dt_CFL) with "
                        "dt_CFL the step's CFL bound: the same where the CFL limit sets the time step, less where "
                        "the viscous (or another) limit makes the steps shorter, so that the shifting per unit "
                        "time does not grow as dt ~ h^2 -> 0.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Output");
    {
      prm.declare_entry("Directory", "veisph-run", Patterns::DirectoryName(), "Where the run writes its files.");
      prm.declare_entry("Interval", "0.1", Patterns::Double(0), "Simulated time between outputs.");
      prm.declare_entry("Write particles", "true", Patterns::Bool(),
                        "Write the particles at every output time (see 'Particle format').");
      prm.declare_entry("Particle format", "vtu", Patterns::Selection("vtu|hdf5"),
                        "vtu: solution-NNNNN.pvtu with one .vtu per rank, listed in solution.pvd. hdf5: one "
                        "solution-NNNNN.h5 per output time written with parallel HDF5, listed in solution.xdmf "
                        "(open that in ParaView); tensor fields are written as scalar components "
                        "(conformation_xx, _xy, _yx, _yy).");
      prm.declare_entry("Progress interval", "100", Patterns::Integer(1), "Steps between progress lines.");
      prm.declare_entry("Reference solution", "none",
                        Patterns::Selection("none|taylor green|poiseuille|plane couette|waters king"),
                        "Analytic solution to compare with at every output time (errors.csv): 'taylor green' (unit "
                        "periodic box), 'poiseuille' (Newtonian start-up between the bottom and top walls, driven "
                        "by the x body force), 'plane couette' (start-up between the moving bottom and top walls), "
                        "'waters king' (Oldroyd-B channel start-up).");
      prm.declare_entry("Error bound", "0", Patterns::Double(0),
                        "If > 0: the run fails unless the velocity L-infinity error (relative to the analytic maximum "
                        "speed) stays at most this at every output time after t = 0.");
      prm.declare_entry("Test mode", "false", Patterns::Bool(),
                        "Deterministic screen output for regression tests: no timings, errors printed to 2 digits.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Parallel");
    {
      prm.declare_entry("Load balancing", "true", Patterns::Bool(),
                        "Repartition the background mesh among the MPI ranks by particle count (a cell weighs "
                        "1 + 16 x its particles) at the start and whenever the load check finds an imbalance.");
      prm.declare_entry("Balance interval", "50", Patterns::Integer(1), "Steps between load checks.");
      prm.declare_entry("Imbalance threshold", "1.05", Patterns::Double(1),
                        "Repartition when (most owned particles on a rank) / (mean per rank) exceeds this.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Checkpoint");
    {
      prm.declare_entry("Interval steps", "0", Patterns::Integer(0),
                        "Write a checkpoint every this many steps (0: not by step count).");
      prm.declare_entry("Interval minutes", "0", Patterns::Double(0),
                        "Write a checkpoint after this many wall-clock minutes since the last one (0: not by wall "
                        "time).");
      prm.declare_entry("Keep", "2", Patterns::Integer(1), "Number of checkpoints kept; older ones are removed.");
      prm.declare_entry("At end", "true", Patterns::Bool(),
                        "When checkpointing is on (an interval > 0), also write one when the run ends or fails. A "
                        "failed run always writes one of its last good state.");
      prm.declare_entry("Resume from", "", Patterns::Anything(),
                        "A checkpoint directory (OUTPUT/checkpoints/step-NNNNNNNNN) or an output directory (its "
                        "latest complete checkpoint is used) to continue from; empty: start from the initial "
                        "conditions. The command-line option --resume DIR sets this.");
    }
    prm.leave_subsection();
  }



  void
  Parameters::parse(ParameterHandler &prm, const std::string &source_name)
  {
    source = source_name;

    prm.enter_subsection("Time");
    time.end_time            = prm.get_double("End time");
    time.cfl_coefficient     = prm.get_double("CFL coefficient");
    time.viscous_coefficient = prm.get_double("Viscous coefficient");
    time.force_coefficient   = prm.get_double("Force coefficient");
    time.maximum_time_step   = prm.get_double("Maximum time step");
    time.elastic_coefficient = prm.get_double("Elastic coefficient");
    time.maximum_speed       = prm.get_double("Maximum speed");
    time.maximum_steps       = prm.get_integer("Maximum steps");
    time.scheme              = prm.get("Scheme");
    prm.leave_subsection();
    require_positive(time.cfl_coefficient, source, "Time", "CFL coefficient");
    require_positive(time.viscous_coefficient, source, "Time", "Viscous coefficient");
    require_positive(time.force_coefficient, source, "Time", "Force coefficient");
    require_positive(time.maximum_time_step, source, "Time", "Maximum time step");
    require_positive(time.elastic_coefficient, source, "Time", "Elastic coefficient");
    require_positive(time.maximum_speed, source, "Time", "Maximum speed");

    prm.enter_subsection("Discretisation");
    discretisation.particle_spacing       = prm.get_double("Particle spacing");
    discretisation.smoothing_length_ratio = prm.get_double("Smoothing length ratio");
    discretisation.kernel                 = prm.get("Kernel");
    discretisation.laplacian              = prm.get("Laplacian");
    discretisation.pressure_laplacian     = prm.get("Pressure Laplacian");
    if (discretisation.pressure_laplacian == "same")
      discretisation.pressure_laplacian = discretisation.laplacian;
    discretisation.morris_regulariser     = prm.get_double("Morris regulariser");
    discretisation.gradient_weight        = prm.get("Least-squares weight") == "kernel gradient";
    discretisation.cell_width_factor      = prm.get_integer("Cell width factor");
    discretisation.wall_curvature_correction = prm.get_bool("Wall curvature correction");
    discretisation.single_precision_weights  = prm.get("Pair weight precision") == "single";
    prm.leave_subsection();
    require_positive(discretisation.particle_spacing, source, "Discretisation", "Particle spacing");
    if (discretisation.pressure_laplacian == "consistent" && discretisation.laplacian != "consistent")
      input_error(source, "Discretisation", "Pressure Laplacian",
                  "'consistent' needs 'Laplacian = consistent' (the PPE then uses the viscous term's weights)");
    if (discretisation.gradient_weight && discretisation.laplacian != "consistent")
      input_error(source, "Discretisation", "Least-squares weight",
                  "'kernel gradient' weights the consistent Laplacian's fit; it needs 'Laplacian = consistent'");
    if (!(discretisation.smoothing_length_ratio >= 0.5 && discretisation.smoothing_length_ratio <= 4))
      input_error(source, "Discretisation", "Smoothing length ratio", "must lie in [0.5, 4]");

    prm.enter_subsection("Physics");
    physics.viscosity_ratio   = prm.get_double("Viscosity ratio");
    physics.prandtl_number    = prm.get_double("Prandtl number");
    physics.rayleigh_number   = prm.get_double("Rayleigh number");
    physics.elasticity_number = prm.get_double("Elasticity number");
    physics.model             = prm.get("Constitutive model");
    physics.fene_L2           = prm.get_double("FENE L2");
    physics.ptt_epsilon       = prm.get_double("PTT epsilon");
    physics.giesekus_alpha    = prm.get_double("Giesekus alpha");
    physics.evss_alpha        = prm.get_double("EVSS alpha");
    physics.formulation       = prm.get("Conformation formulation");
    physics.mirror_stress     = prm.get("Mirror stress");
    physics.body_force        = prm.get("Body force");
    physics.ale_correction    = prm.get_bool("ALE velocity correction");
    physics.ale_conformation_correction = prm.get_bool("ALE conformation correction");
    physics.conformation_diffusivity    = prm.get_double("Conformation diffusivity");
    prm.leave_subsection();
    require_positive(physics.prandtl_number, source, "Physics", "Prandtl number");
    require_positive(physics.rayleigh_number, source, "Physics", "Rayleigh number");
    check_expression(physics.body_force, 2, source, "Physics", "Body force");
    if (physics.model != "newtonian")
      {
        if (!(physics.elasticity_number > 0))
          input_error(source, "Physics", "Elasticity number",
                      "a viscoelastic model needs El > 0 (Wi = El Re is the relaxation time)");
        if (!(physics.viscosity_ratio < 1))
          input_error(source, "Physics", "Viscosity ratio",
                      "a viscoelastic model needs beta < 1 (beta = 1 leaves no polymer viscosity)");
        if ((physics.model == "fene-p" || physics.model == "fene-cr") && !(physics.fene_L2 > 2))
          input_error(source, "Physics", "FENE L2", "must be > 2 (tr A = 2 at rest), got " +
                                                       std::to_string(physics.fene_L2));
        if (physics.model == "giesekus" && !(physics.giesekus_alpha > 0))
          input_error(source, "Physics", "Giesekus alpha", "must satisfy 0 < alpha <= 0.5");
      }
    else if (physics.evss_alpha > 0)
      input_error(source, "Physics", "EVSS alpha", "applies to viscoelastic models only; set it to 0");
    else if (physics.conformation_diffusivity > 0)
      input_error(source, "Physics", "Conformation diffusivity", "applies to viscoelastic models only; set it to 0");

    prm.enter_subsection("Initial conditions");
    initial_conditions.velocity     = prm.get("Velocity");
    initial_conditions.fluid_region = prm.get("Fluid region");
    prm.leave_subsection();
    check_expression(initial_conditions.velocity, 2, source, "Initial conditions", "Velocity");
    check_expression(initial_conditions.fluid_region, 1, source, "Initial conditions", "Fluid region");

    prm.enter_subsection("Geometry");
    {
      geometry.nodes.clear();
      for (const auto &node : dealii::Utilities::split_string_list(prm.get("Nodes"), ';'))
        {
          const auto xy = dealii::Utilities::string_to_double(dealii::Utilities::split_string_list(node, ','));
          geometry.nodes.emplace_back(xy[0], xy[1]);
        }
      geometry.patch_types = dealii::Utilities::split_string_list(prm.get("Patch types"), ',');
      geometry.periodic_partners.clear();
      for (const int p : dealii::Utilities::string_to_int(dealii::Utilities::split_string_list(prm.get("Periodic partners"), ',')))
        geometry.periodic_partners.push_back(p);
      geometry.patch_velocities = dealii::Utilities::split_string_list(prm.get("Patch velocities"), ';');
      geometry.circles.clear();
      for (const auto &circle : dealii::Utilities::split_string_list(prm.get("Circles"), ';'))
        {
          const auto v = dealii::Utilities::string_to_double(dealii::Utilities::split_string_list(circle, ','));
          geometry.circles.push_back({{v[0], v[1], v[2], v[3]}});
        }
    }
    prm.leave_subsection();
    for (unsigned int k = 0; k < geometry.patch_types.size(); ++k)
      if (geometry.patch_types[k] == "open")
        input_error(source, "Geometry", "Patch types",
                    "patch " + std::to_string(k + 1) +
                      " is 'open', but open patches (free surfaces, inflow, outflow) are not implemented yet: "
                      "the pressure Poisson equation has no condition there and cannot be solved. Use 'wall' "
                      "or 'periodic'");
    for (unsigned int k = 0; k < geometry.patch_velocities.size(); ++k)
      check_expression(geometry.patch_velocities[k], 1, source, "Geometry",
                       "Patch velocities", " of patch " + std::to_string(k + 1));

    prm.enter_subsection("Pressure solver");
    pressure_solver.tolerance          = prm.get_double("Tolerance");
    pressure_solver.maximum_iterations = prm.get_integer("Maximum iterations");
    pressure_solver.initial_guess      = prm.get("Initial guess");
    pressure_solver.on_failure         = prm.get("On non-convergence");
    pressure_solver.preconditioner     = prm.get("Preconditioner");
    pressure_solver.matrix_free        = prm.get("Operator") == "matrix-free";
    pressure_solver.null_space         = prm.get("Null space");
    pressure_solver.method             = prm.get("Method");
    pressure_solver.single_precision_operator = prm.get("Operator precision") == "single";
    prm.leave_subsection();
    if (pressure_solver.single_precision_operator && !pressure_solver.matrix_free)
      input_error(source, "Pressure solver", "Operator precision",
                  "'single' applies to the matrix-free operator only (set 'Operator = matrix-free', or 'Operator "
                  "precision = double' for the assembled matrix)");
    if (!(pressure_solver.tolerance > 0 && pressure_solver.tolerance < 1))
      input_error(source, "Pressure solver", "Tolerance", "must lie in (0, 1)");
    if (pressure_solver.method == "cg")
      {
        const auto why_not = [&]() -> std::string {
          if (discretisation.pressure_laplacian != "morris")
            return "the consistent pressure Laplacian is not symmetric (use 'Discretisation/Pressure Laplacian = "
                   "morris')";
          if (!geometry.circles.empty())
            return "the mirrors of circles are not reflections, so the operator is not symmetric";
          if (pressure_solver.preconditioner != "jacobi")
            return "it is implemented with the Jacobi preconditioner only";
          if (pressure_solver.null_space != "mean")
            return "a pinned particle makes the operator unsymmetric (use 'Null space = mean')";
          return "";
        };
        const std::string reason = why_not();
        if (!reason.empty())
          input_error(source, "Pressure solver", "Method", "'cg' needs a symmetric operator: " + reason);
      }

    prm.enter_subsection("Shifting");
    shifting.enable              = prm.get_bool("Enable");
    shifting.coefficient         = prm.get_double("Coefficient");
    shifting.tensile_coefficient = prm.get_double("Tensile coefficient");
    shifting.tensile_exponent    = prm.get_double("Tensile exponent");
    shifting.maximum_shift       = prm.get_double("Maximum shift");
    shifting.diffusion           = prm.get("Diffusion");
    prm.leave_subsection();
    if (shifting.maximum_shift > 0.5)
      input_error(source, "Shifting", "Maximum shift", "must be at most 0.5 (units of h)");

    prm.enter_subsection("Output");
    output.directory          = prm.get("Directory");
    output.interval           = prm.get_double("Interval");
    output.write_particles    = prm.get_bool("Write particles");
    output.particle_format    = prm.get("Particle format");
    output.progress_interval  = prm.get_integer("Progress interval");
    output.reference_solution = prm.get("Reference solution");
    output.error_bound        = prm.get_double("Error bound");
    output.test_mode          = prm.get_bool("Test mode");
    prm.leave_subsection();
    prm.enter_subsection("Parallel");
    parallel.load_balancing      = prm.get_bool("Load balancing");
    parallel.balance_interval    = prm.get_integer("Balance interval");
    parallel.imbalance_threshold = prm.get_double("Imbalance threshold");
    prm.leave_subsection();

    prm.enter_subsection("Checkpoint");
    checkpoint.interval_steps   = prm.get_integer("Interval steps");
    checkpoint.interval_minutes = prm.get_double("Interval minutes");
    checkpoint.keep             = prm.get_integer("Keep");
    checkpoint.at_end           = prm.get_bool("At end");
    checkpoint.resume           = dealii::Utilities::trim(prm.get("Resume from"));
    prm.leave_subsection();

    if (output.error_bound > 0 && output.reference_solution == "none")
      input_error(source, "Output", "Error bound", "needs a 'Reference solution' other than none");
    require_positive(output.interval, source, "Output", "Interval");
    if (output.directory.empty())
      input_error(source, "Output", "Directory", "must not be empty");
    const std::string normalised = std::filesystem::path(output.directory).lexically_normal().string();
    if (normalised == "output" || normalised == "output/")
      input_error(source, "Output", "Directory",
                  "'output' is reserved (deal.II's test harness writes a file of that name); choose another name");
  }
} // namespace veisph
