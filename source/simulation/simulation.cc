// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/data_out_base.h>
#include <deal.II/base/function_parser.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <veisph/io/analytic.h>
#include <veisph/io/checkpoint.h>
#include <veisph/boundary/candidates.h>
#include <veisph/rheology/conformation.h>
#include <veisph/rheology/constitutive_model.h>
#include <veisph/boundary/geometry.h>
#include <veisph/core/hash.h>
#include <veisph/sph/kernel.h>
#include <veisph/boundary/mirrors.h>
#include <veisph/sph/neighbour_list.h>
#include <veisph/sph/operators.h>
#include <veisph/particles/particle_system.h>
#include <veisph/pressure/pressure_solver.h>
#include <veisph/core/run_failure.h>
#include <veisph/simulation/simulation.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>

namespace veisph
{
  using namespace dealii;

  namespace
  {
    const std::map<std::string, double> constants{{"pi", numbers::PI}};

    /** A FunctionParser of x, y, t for ';'-separated expressions. */
    std::unique_ptr<FunctionParser<dim>>
    make_function(const std::string &expressions, const unsigned int n_components)
    {
      auto f = std::make_unique<FunctionParser<dim>>(n_components);
      f->initialize("x,y,t", Utilities::split_string_list(expressions, ';'), constants, true);
      return f;
    }

    /** Write @p text to @p file atomically (temporary name, then rename). */
    void
    write_atomically(const std::string &file, const std::string &text)
    {
      const std::string tmp = file + ".tmp";
      {
        std::ofstream out(tmp);
        out << text;
        AssertThrow(out.good(), ExcMessage("Could not write " + tmp));
      }
      std::filesystem::rename(tmp, file);
    }
  } // namespace



  struct Simulation::Implementation
  {
    Implementation(const MPI_Comm comm, const Parameters &prm)
      : communicator(comm)
      , rank(Utilities::MPI::this_mpi_process(comm))
      , pcout(std::cout, rank == 0)
      , parameters(prm)
      , kernel(prm.discretisation.kernel,
               prm.discretisation.smoothing_length_ratio * prm.discretisation.particle_spacing)
      , pressure_solver(comm, prm.pressure_solver)
    {}

    void setup(const std::string &original_input, const std::string &used_parameters);
    void advance();
    void write_statistics_row(const double wall);
    void write_output();
    /** The time step; @p cfl_bound returns its CFL limit (for 'Shifting/Diffusion = advective'). */
    double compute_time_step(double &cfl_bound) const;
    void reflect_escapees(std::vector<Point2> &x) const;
    void correct_wall_mirrors(const double t);
    void update_polymer_stress(const double dt);
    void resume(const std::string &path);
    void write_checkpoint();
    /**
     * Load check (collective): repartition by particle count if the most
     * loaded rank owns more than the threshold times the mean, then gather.
     */
    void balance_load();
    /** Whether a checkpoint is due after this step (collective: rank 0's clock decides). */
    bool checkpoint_due();
    /** Order-independent 64-bit hash of ids, positions and properties of all particles. */
    std::uint64_t state_hash() const;
    /**
     * One order-independent hash per named field ("position" first, then
     * the PropertyLayout fields sorted by name), each over the ids and that
     * field's values of all particles: the same whatever the order of the
     * fields in the layout or of the particles on the ranks. Collective.
     */
    std::vector<std::pair<std::string, std::uint64_t>> field_hashes() const;
    /** Wall time of the run, including the time before a resume. */
    double wall_time() const
    {
      return wall_offset + wall_clock.wall_time();
    }

    MPI_Comm           communicator;
    unsigned int       rank;
    ConditionalOStream pcout;
    /** Created when the run starts, so that a failed set-up leaves no timer to finalise. */
    std::unique_ptr<TimerOutput> timer;
    Parameters         parameters;
    Kernel             kernel;
    PressureSolver     pressure_solver;

    std::unique_ptr<FunctionParser<dim>>              body_force;
    std::unique_ptr<FunctionParser<dim>>              initial_velocity;
    std::unique_ptr<FunctionParser<dim>>              fluid_region;
    std::vector<std::unique_ptr<FunctionParser<dim>>> patch_velocity;
    bool                                              constant_force = false;
    Vector2                                           force_value;

    std::unique_ptr<Geometry>       geometry;
    std::unique_ptr<ParticleSystem> particles;
    PropertyLayout                  layout;
    unsigned int                    velocity_offset = 0;
    unsigned int                    pressure_offset = 0;
    /** With 'Initial guess = extrapolated': particles also store the pressure of the step before. */
    bool                            extrapolate_pressure     = false;
    unsigned int                    previous_pressure_offset = 0;
    /** Whether wall mirrors carry the wall-curvature correction (particles then store grad p, as with Verlet). */
    bool                            wall_curvature = false;
    /** 'Time/Scheme = verlet': the step uses the pressure gradient of its start (stored by particles). */
    bool                            verlet = false;
    /** Whether particles store their grad p of the last step (wall curvature correction, Verlet). */
    bool                            store_pressure_gradient  = false;
    unsigned int                    pressure_gradient_offset = 0;

    /** viscosity: the total 1/Re; momentum_viscosity: the predictor's (1/Re, or (beta + alpha_evss)/Re). */
    double       dx = 0, h = 0, volume = 0, viscosity = 0, momentum_viscosity = 0;
    ConstitutiveModel model;
    bool              viscoelastic        = false;
    unsigned int      conformation_offset = 0;
    double            polymer_coefficient = 0;
    double            max_trace = 0, min_eigenvalue = 0;
    double       time = 0;
    unsigned int step = 0;
    unsigned int output_counter = 0;
    double       next_output_time = 0;
    bool         output_written_this_step = false;
    Timer        wall_clock;
    /** Step of the last particle output (none yet: the largest unsigned). */
    unsigned int last_output_step = std::numeric_limits<unsigned int>::max();
    bool         resumed          = false;
    double       wall_offset      = 0;
    double       last_checkpoint_wall = 0;
    unsigned int last_checkpoint_step = std::numeric_limits<unsigned int>::max();
    /** The particles at the start of the current step, to return to if it fails. */
    ParticleSnapshot snapshot;

    RealParticles  real;
    CandidateSet   candidates;
    NeighbourList  neighbours;
    operators::LaplacianType laplacian_type = operators::LaplacianType::consistent;
    /** Whether the PPE uses the viscous Laplacian's weights (then they are stored per pair). */
    bool                     same_laplacian = false;

    // per step results for statistics
    double       last_dt = 0;
    PressureSolver::Result last_solve;
    double       max_shift = 0;
    unsigned int n_mirrors = 0;

    // scratch
    std::vector<Vector2> u_old, u_star, u_cand, delta_r, lap_u, grad_p, force_at;
    std::vector<Matrix2> grad_u, stress_real, stress_cand;
    std::vector<Vector2> polymer_force;
    std::vector<double>  component_values;
    std::vector<Vector2> component_gradient;
    std::vector<Matrix2> field_real, field_cand;
    std::vector<SymmetricMatrix2> field_shifted;
    /** The field copied to every candidate (the diffusion's images). */
    std::vector<Matrix2>          field_images;
    /** dt kappa lap f of every owned particle ('Conformation diffusivity'). */
    std::vector<SymmetricMatrix2> field_diffusion;
    bool                 extrapolate_stress = false;
    unsigned int         stress_gradient_offset = 0;
    std::vector<double>  div_u, pressure, p_cand;
    std::vector<Point2>  x_old;
    /** grad C of the shifting (tensile-corrected), formed by NeighbourList::build(). */
    ConcentrationGradient concentration_gradient;

    std::ofstream                             statistics;
    std::ofstream                             errors;
    std::vector<std::pair<double, std::string>> pvd_records;
    double                                    max_linf_error = 0;
    unsigned int                              n_structure_rebuilds = 0;
    unsigned int                              n_rebalances = 0;
    /** max / mean of the owned particles at the last load check. */
    double                                    load_imbalance = 1;
  };



  Simulation::Simulation(const MPI_Comm comm, const Parameters &parameters, const std::string &original_input,
                         const std::string &used_parameters)
    : impl(std::make_unique<Implementation>(comm, parameters))
  {
    impl->setup(original_input, used_parameters);
  }



  Simulation::~Simulation() = default;



  void
  Simulation::get_state(std::vector<unsigned int> &ids, std::vector<Point2> &positions,
                        std::vector<Vector2> &velocities) const
  {
    const auto &       s  = *impl;
    const unsigned int np = s.layout.n_properties;
    ids.assign(s.real.id.begin(), s.real.id.begin() + s.real.n_local);
    positions.assign(s.real.position.begin(), s.real.position.begin() + s.real.n_local);
    velocities.resize(s.real.n_local);
    for (unsigned int i = 0; i < s.real.n_local; ++i)
      velocities[i] = Vector2({s.real.properties[std::size_t(i) * np + s.velocity_offset],
                               s.real.properties[std::size_t(i) * np + s.velocity_offset + 1]});
  }



  void
  Simulation::Implementation::setup(const std::string &original_input, const std::string &used_parameters)
  {
    const auto &prm = parameters;
    dx              = prm.discretisation.particle_spacing;
    h               = kernel.smoothing_length();
    volume          = dx * dx;
    viscosity       = 1.0 / prm.physics.reynolds_number();
    model           = prm.rheology.model;
    viscoelastic    = model.is_viscoelastic();
    momentum_viscosity =
      viscoelastic ? (prm.physics.viscosity_ratio + prm.rheology.evss_alpha) / prm.physics.reynolds_number() : viscosity;
    if (viscoelastic)
      polymer_coefficient = (1 - prm.physics.viscosity_ratio) /
                            (prm.physics.reynolds_number() * prm.physics.weissenberg_number());
    laplacian_type  = prm.discretisation.laplacian;
    same_laplacian  = prm.discretisation.pressure_laplacian == prm.discretisation.laplacian;

    body_force       = make_function(prm.physics.body_force, 2);
    initial_velocity = make_function(prm.initial_conditions.velocity, 2);
    fluid_region     = make_function(prm.initial_conditions.fluid_region, 1);
    {
      const std::string &f = prm.physics.body_force;
      constant_force       = f.find_first_of("xyt") == std::string::npos;
      force_value          = Vector2({body_force->value(Point2(), 0), body_force->value(Point2(), 1)});
    }

    std::vector<std::function<double(const Point2 &, const double)>> velocities;
    for (const auto &expression : prm.geometry.patch_velocities)
      {
        patch_velocity.push_back(make_function(expression, 1));
        FunctionParser<dim> *f = patch_velocity.back().get();
        velocities.emplace_back([f](const Point2 &x, const double t) {
          f->set_time(t);
          return f->value(x);
        });
      }
    std::vector<Circle> circles;
    for (const auto &c : prm.geometry.circles)
      circles.push_back(Circle{Point2(c[0], c[1]), c[2], c[3]});
    geometry = std::make_unique<Geometry>(prm.geometry.nodes, prm.geometry.patch_types, prm.geometry.periodic_partners, velocities,
                                          circles, prm.source);
    geometry->check_resolution(kernel.support_radius(), dx);

    // output directory: created and tested on rank 0, the verdict shared
    const std::string &dir = prm.output.directory;
    int                ok  = 1;
    std::string        why;
    if (rank == 0)
      {
        try
          {
            std::filesystem::create_directories(dir);
            std::ofstream probe(dir + "/.veisph-write-test");
            ok = probe.good() ? 1 : 0;
            probe.close();
            std::filesystem::remove(dir + "/.veisph-write-test");
          }
        catch (const std::exception &e)
          {
            ok  = 0;
            why = e.what();
          }
      }
    ok = Utilities::MPI::broadcast(communicator, ok, 0);
    AssertThrow(ok == 1, ExcMessage("Invalid input in " + prm.source +
                                    ", subsection 'Output', entry 'Directory': cannot create or write the directory <" +
                                    dir + "> " + why));
    if (rank == 0)
      {
        write_atomically(dir + "/original.prm", original_input);
        write_atomically(dir + "/used.prm", used_parameters);
      }

    velocity_offset = layout.add("velocity", 2, true);
    pressure_offset = layout.add("pressure", 1, false);
    extrapolate_pressure = prm.pressure_solver.initial_guess == InitialGuess::extrapolated;
    if (extrapolate_pressure)
      previous_pressure_offset = layout.add("previous_pressure", 1, false);
    neighbours.set_single_precision(prm.discretisation.single_precision_weights);
    wall_curvature  = prm.discretisation.wall_curvature_correction;
    if (wall_curvature)
      {
        wall_curvature = prm.geometry.has_walls();
      }
    verlet                  = prm.time.scheme == TimeScheme::verlet;
    store_pressure_gradient = wall_curvature || verlet;
    if (store_pressure_gradient)
      pressure_gradient_offset = layout.add("pressure_gradient", 2, true);
    if (viscoelastic)
      conformation_offset = layout.add("conformation", 4, false);
    extrapolate_stress = viscoelastic && prm.rheology.mirror_stress == MirrorStress::extrapolate;
    if (extrapolate_stress)
      stress_gradient_offset = layout.add("stress_gradient", 8, false);


    particles = std::make_unique<ParticleSystem>(communicator, *geometry, dx, kernel.support_radius(),
                                                 prm.discretisation.cell_width_factor, layout, prm.source);
    const double clearance = 0.25 * dx;
    if (!prm.checkpoint.resume.empty())
      resume(prm.checkpoint.resume);
    else
    particles->create_lattice(
      [&](const Point2 &x) { return geometry->in_fluid(x, clearance) && fluid_region->value(x) > 0; },
      [&](const Point2 &x, double *props) {
        props[velocity_offset]     = initial_velocity->value(x, 0);
        props[velocity_offset + 1] = initial_velocity->value(x, 1);
        props[pressure_offset]     = 0;
        if (extrapolate_pressure)
          props[previous_pressure_offset] = 0;
        if (store_pressure_gradient)
          props[pressure_gradient_offset] = props[pressure_gradient_offset + 1] = 0;
        if (viscoelastic)
          {
            const SymmetricMatrix2 A0 = model.rest_state();
            props[conformation_offset]     = A0[0][0];
            props[conformation_offset + 1] = A0[0][1];
            props[conformation_offset + 2] = A0[1][0];
            props[conformation_offset + 3] = A0[1][1];
            if (extrapolate_stress)
              for (unsigned int q = 0; q < 8; ++q)
                props[stress_gradient_offset + q] = 0;
          }
      });
    AssertThrow(particles->n_global_particles() > 0,
                ExcMessage("Invalid input in " + prm.source +
                           ": no fluid particle was created; check 'Fluid region' and the geometry"));

    const auto cells = particles->n_cells();
    pcout << "veisph: case "
          << (prm.output.test_mode ? std::filesystem::path(prm.source).filename().string() : prm.source) << "\n"
          << "  particles " << particles->n_global_particles();
    if (!prm.output.test_mode)
      pcout << " on " << Utilities::MPI::n_mpi_processes(communicator) << " rank(s)";
    pcout << ", background cells " << cells[0] << " x " << cells[1] << "\n"
          << "  dx = " << dx << ", h = " << h << " (" << Kernel::type_names.name(prm.discretisation.kernel) << " kernel, support "
          << kernel.support_radius() << "), Laplacian " << operators::laplacian_names.name(prm.discretisation.laplacian) << " (pressure: " << operators::laplacian_names.name(prm.discretisation.pressure_laplacian)
          << ")\n"
          << "  Re = " << prm.physics.reynolds_number() << ", Wi = " << prm.physics.weissenberg_number()
          << ", beta = " << prm.physics.viscosity_ratio << ", model " << ConstitutiveModel::name(prm.rheology.model.type())
          << " (kinematic viscosity " << viscosity;
    if (viscoelastic)
      pcout << ", solvent " << momentum_viscosity << ", " << conformation_formulation_names.name(prm.rheology.formulation) << " conformation";
    pcout << ")\n"
          << "  output in " << dir << std::endl;

    if (rank == 0 && !resumed)
      {
        statistics.open(dir + "/statistics.csv");
        statistics << "step,time,dt,particles,ppe_iterations,ppe_residual,kinetic_energy,max_speed,max_shift,"
                      "mirrors,wall_seconds"
                   << (viscoelastic ? ",max_trace,min_eigenvalue" : "") << "\n";
        statistics.flush();
        if (prm.output.reference_solution != ReferenceSolution::none)
          {
            errors.open(dir + "/errors.csv");
            errors << "time,velocity_l2_error,velocity_linf_error,kinetic_energy,kinetic_energy_exact\n";
            errors.flush();
          }
      }

    particles->sort();
    particles->gather(real);
    // a resumed run keeps the partition it was saved with (same rank count)
    if (!resumed)
      balance_load();
    wall_clock.restart();
    last_checkpoint_wall = 0;
  }



  double
  Simulation::Implementation::compute_time_step(double &cfl_bound) const
  {
    double umax = 0, fmax = 0;
    body_force->set_time(time);
    for (unsigned int i = 0; i < real.n_local; ++i)
      {
        const double *u = &real.properties[std::size_t(i) * layout.n_properties + velocity_offset];
        umax            = std::max(umax, u[0] * u[0] + u[1] * u[1]);
        if (!constant_force)
          {
            const double fx = body_force->value(real.position[i], 0), fy = body_force->value(real.position[i], 1);
            fmax = std::max(fmax, fx * fx + fy * fy);
          }
      }
    if (constant_force)
      fmax = force_value.norm_square();
    umax = std::sqrt(Utilities::MPI::max(umax, communicator));
    fmax = std::sqrt(Utilities::MPI::max(fmax, communicator));
    const auto &t  = parameters.time;
    // umax is global: every rank decides alike
    if (!(std::isfinite(umax) && umax <= t.maximum_speed))
      throw RunFailure("Velocity blow-up: max |u| = " + std::to_string(umax) + " exceeds 'Maximum speed' (" +
                       std::to_string(t.maximum_speed) + ", subsection Time) after step " + std::to_string(step) +
                       ", t = " + std::to_string(time) + ".");
    double      dt = std::min(t.maximum_time_step, t.viscous_coefficient * h * h / viscosity);
    cfl_bound      = t.cfl_coefficient * h / std::max(umax, 1e-10);
    dt             = std::min(dt, cfl_bound);
    if (fmax > 0)
      dt = std::min(dt, t.force_coefficient * std::sqrt(h / fmax));
    if (viscoelastic)
      {
        const double beta = parameters.physics.viscosity_ratio;
        const double wave = std::sqrt((1 - beta) / (parameters.physics.reynolds_number() *
                                                     parameters.physics.weissenberg_number()));
        dt = std::min(dt, t.elastic_coefficient * h / wave);
        // the explicit conformation diffusion: the viscous limit with kappa
        const double kappa = parameters.rheology.conformation_diffusivity;
        if (kappa > 0)
          dt = std::min(dt, t.viscous_coefficient * h * h / kappa);
      }
    // land exactly on output times and the end time
    const double next_stop = std::min(next_output_time, t.end_time);
    if (next_stop - time < dt * (1 + 1e-9))
      dt = next_stop - time;
    else if (next_stop - time < 2 * dt)
      dt = 0.5 * (next_stop - time);
    return dt;
  }



  void
  Simulation::Implementation::reflect_escapees(std::vector<Point2> &x) const
  {
    const double support = kernel.support_radius();
    for (unsigned int i = 0; i < real.n_local; ++i)
      {
        for (const auto &patch : geometry->get_patches())
          {
            if (patch.type != PatchType::wall)
              continue;
            const Vector2 n = patch.normal();
            const double  d = (x[i] - patch.a) * n;
            const double  s = (x[i] - patch.a) * patch.tangent();
            if (d < 0 && d > -support && s >= 0 && s <= patch.length())
              x[i] -= 2 * d * n;
          }
        for (const auto &c : geometry->get_circles())
          {
            const Vector2 rel = x[i] - c.centre;
            const double  rho = rel.norm();
            const double  R   = std::abs(c.radius);
            if ((c.radius > 0 && rho < R && rho > 0) || (c.radius < 0 && rho > R))
              x[i] = c.centre + (2 * R - rho) / rho * rel;
          }
      }
  }



  void
  Simulation::Implementation::correct_wall_mirrors(const double t)
  {
    // At a no-slip wall moving at constant speed the momentum equation reduces
    // to nu d^2 u_t / dn^2 = d p / dt - f_t. For a viscoelastic fluid the
    // total viscosity nu = 1/Re is used: in steady shear the polymer shear
    // stress adds (1 - beta)/Re to the solvent's beta/Re (exact for
    // Oldroyd-B); feeding back the lagged polymer force instead was unstable. The odd reflection u_m = 2 U_w - u
    // implies a zero curvature there; adding (dp/dt - f_t) d^2 / nu to the
    // mirror's tangential velocity makes the mirror carry the quadratic
    // extension of the profile instead (d: distance of the parent from the
    // wall). grad p is the parent's from the previous step.
    const unsigned int np = layout.n_properties;
    body_force->set_time(t);
    for (unsigned int c = candidates.n_real; c < candidates.size(); ++c)
      if (candidates.kind[c] == CandidateKind::wall_mirror)
        {
          const unsigned int src  = candidates.source[c];
          const Point2 &     x    = real.position[src];
          const Vector2      n    = candidates.normal[c];
          const Vector2      tang({n[1], -n[0]});
          const double       d    = 0.5 * (x - candidates.position[c]).norm();
          const double *     gp   = &real.properties[std::size_t(src) * np + pressure_gradient_offset];
          const Vector2      f    = constant_force ? force_value :
                                                    Vector2({body_force->value(x, 0), body_force->value(x, 1)});
          const Vector2 g({gp[0] - f[0], gp[1] - f[1]});
          const double  curv = (g * tang) / viscosity;
          candidates.velocity_offset[c] += (curv * d * d) * tang;
        }
  }



  void
  Simulation::Implementation::update_polymer_stress(const double dt)
  {
    // Conformation A^n -> A^{n+1} per owned particle (log or plain
    // formulation), polymer stress tau_p = f_S(A) with the EVSS split
    // Phi = tau_p - alpha Wi/(1 - beta) (grad u + grad u^T), ghosts and mirrors
    // of Phi, and the polymer force c_p div Phi.
    TimerOutput::Scope scope(*timer, "polymer stress");
    const unsigned int np      = layout.n_properties;
    const unsigned int n_local = real.n_local;
    const unsigned int n_real  = real.size();
    const auto &       phys    = parameters.rheology;
    const double       Wi      = parameters.physics.weissenberg_number();
    const double       evss    = phys.evss_alpha * Wi / (1 - parameters.physics.viscosity_ratio);
    const bool         log_form = phys.formulation == ConformationFormulation::log;
    stress_real.resize(n_real);
    // ALE shifting correction: the field (Psi = log A, or A itself) carried
    // to the shifted position, f(x + dr) = f + grad f . dr, with grad f of
    // the step's start values over real particles, ghosts and mirror images
    const auto conformation_at = [&](const unsigned int i) {
      const double *   a = &real.properties[std::size_t(i) * np + conformation_offset];
      SymmetricMatrix2 A;
      A[0][0] = a[0];
      A[0][1] = a[1];
      A[1][1] = a[3];
      return A;
    };
    const bool ale = phys.ale_conformation_correction && parameters.shifting.enable;
    // artificial diffusion kappa lap f of the field, explicit (from the step's start values)
    const bool diffuse = phys.conformation_diffusivity > 0;
    if (ale || diffuse)
      {
        // the field f (Psi or A) of the real particles (and, for the ALE
        // correction, its reflected images on all candidates)
        field_real.resize(n_real);
        for (unsigned int i = 0; i < n_real; ++i)
          {
            const SymmetricMatrix2 A = conformation_at(i);
            const SymmetricMatrix2 f = log_form ? conformation::log(A) : A;
            for (unsigned int r = 0; r < dim; ++r)
              for (unsigned int c = 0; c < dim; ++c)
                field_real[i][r][c] = f[r][c];
          }
        if (ale)
          candidates.expand_tensor_reflected(field_real, field_cand);
      }
    if (diffuse)
      {
        // the images copy their source's field: a zero normal gradient at
        // walls. (The reflected images of field_cand would make the
        // diffusion pull the odd components, the wall shear stress, to zero
        // at the wall: Oldroyd-B Poiseuille's mean error 5e-3 -> 0.6 at
        // kappa = 1e-3.)
        field_images.resize(candidates.size());
        for (unsigned int c = 0; c < candidates.size(); ++c)
          field_images[c] = field_real[candidates.source[c]];
        field_diffusion.assign(n_local, SymmetricMatrix2());
        const double eta2 = parameters.discretisation.morris_regulariser * h * h;
        for (unsigned int i = 0; i < n_local; ++i)
          {
            SymmetricMatrix2 sum;
            for (std::size_t k = neighbours.start[i]; k < neighbours.start[i + 1]; ++k)
              {
                // Morris: lap f_i = sum_j 2 V W'(r)/r r^2/(r^2 + eta^2) (f_i - f_j)
                const double r2 = neighbours.offset(i, k).norm_square();
                const double w  = -2.0 * neighbours.dW[k] * r2 / (r2 + eta2);
                const auto & fj = field_images[neighbours.neighbour[k]];
                sum[0][0] += w * (fj[0][0] - field_real[i][0][0]);
                sum[0][1] += w * (fj[0][1] - field_real[i][0][1]);
                sum[1][1] += w * (fj[1][1] - field_real[i][1][1]);
              }
            field_diffusion[i] = phys.conformation_diffusivity * dt * sum;
          }
      }
    if (ale)
      {
        // field_shifted: the owned particles' f + grad f . dr, the start of their update
        field_shifted.resize(n_local);
        for (unsigned int i = 0; i < n_local; ++i)
          for (unsigned int r = 0; r < dim; ++r)
            for (unsigned int c = r; c < dim; ++c)
              field_shifted[i][r][c] = field_real[i][r][c];
        component_values.resize(candidates.size());
        for (unsigned int q = 0; q < 3; ++q) // xx, xy, yy
          {
            const unsigned int r = q == 2 ? 1 : 0, c = q == 0 ? 0 : 1;
            for (unsigned int k = 0; k < candidates.size(); ++k)
              component_values[k] = field_cand[k][r][c];
            operators::gradient(neighbours, component_values, component_gradient);
            for (unsigned int i = 0; i < n_local; ++i)
              field_shifted[i][r][c] += component_gradient[i] * delta_r[i];
          }
      }
    double       trace_max = 0, eig_min = std::numeric_limits<double>::max();
    unsigned int bad_id = std::numeric_limits<unsigned int>::max();
    for (unsigned int i = 0; i < n_local; ++i)
      {
        double *         a = &real.properties[std::size_t(i) * np + conformation_offset];
        SymmetricMatrix2 A = ale && !log_form ? field_shifted[i] : conformation_at(i);
        if (log_form)
          {
            SymmetricMatrix2 Psi = ale ? field_shifted[i] : conformation::log(A);
            conformation::advance_log_conformation(Psi, grad_u[i], model, Wi, dt);
            if (diffuse)
              Psi += field_diffusion[i];
            A = conformation::exp(Psi);
          }
        else
          {
            conformation::advance_conformation(A, grad_u[i], model, Wi, dt);
            if (diffuse)
              A += field_diffusion[i];
          }
        const double tr   = trace(A);
        const double lmin = conformation::min_eigenvalue(A);
        if (!(std::isfinite(tr) && std::isfinite(lmin) && lmin > 0 && tr < 1e12))
          bad_id = std::min(bad_id, real.id[i]);
        trace_max = std::max(trace_max, tr);
        eig_min   = std::min(eig_min, lmin);
        a[0]      = A[0][0];
        a[1] = a[2] = A[0][1];
        a[3]      = A[1][1];
        const SymmetricMatrix2 tau = model.strain_function(A);
        Matrix2                phi;
        for (unsigned int r = 0; r < dim; ++r)
          for (unsigned int c = 0; c < dim; ++c)
            phi[r][c] = tau[r][c] - evss * (grad_u[i][r][c] + grad_u[i][c][r]);
        stress_real[i] = phi;
      }
    max_trace      = Utilities::MPI::max(trace_max, communicator);
    min_eigenvalue = Utilities::MPI::min(eig_min, communicator);
    bad_id         = Utilities::MPI::min(bad_id, communicator);
    if (bad_id != std::numeric_limits<unsigned int>::max())
      {
        std::ostringstream message;
        message << "the conformation tensor lost positive definiteness or blew up (" << conformation_formulation_names.name(phys.formulation)
                << " formulation) at step " << step + 1 << ", t = " << time + dt << ": first at particle id "
                << bad_id << "; min eigenvalue " << min_eigenvalue << ", max tr A " << max_trace
                << (log_form ? ". Reduce the time step (subsection Time: 'Elastic coefficient', 'CFL coefficient') "
                               "or add solvent-like stabilisation ('EVSS alpha')." :
                               ". Reduce the time step or use 'Conformation formulation = log'.");
        throw RunFailure(message.str());
      }
    particles->update_ghosts(stress_real);
    if (extrapolate_stress)
      {
        // mirrors carry the Taylor extension tau_src + grad tau_src . (x_m - x_src)
        // with the source's gradient from the previous step; periodic images
        // copy their source (kind real at the source's own position)
        stress_cand.resize(candidates.size());
        for (unsigned int c = 0; c < candidates.size(); ++c)
          {
            const unsigned int src = candidates.source[c];
            stress_cand[c]         = stress_real[src];
            if (candidates.base_kind[c] == CandidateKind::real)
              continue;
            // position of the mirror relative to its source, without periodic shifts
            const Vector2 offset      = candidates.position[c] - candidates.shift[c] - real.position[src];
            const double *gradient_of = &real.properties[std::size_t(src) * np + stress_gradient_offset];
            for (unsigned int q = 0; q < 4; ++q)
              stress_cand[c][q / 2][q % 2] += gradient_of[2 * q] * offset[0] + gradient_of[2 * q + 1] * offset[1];
          }
      }
    else if (parameters.rheology.mirror_stress == MirrorStress::copy)
      {
        stress_cand.resize(candidates.size());
        for (unsigned int c = 0; c < candidates.size(); ++c)
          stress_cand[c] = stress_real[candidates.source[c]];
      }
    else
      candidates.expand_stress(stress_real, stress_cand);
    if (extrapolate_stress)
      {
        // with the gradients of the four components at the owned particles, for the next step
        operators::tensor_divergence_and_component_gradients(neighbours, stress_cand, polymer_force,
                                                             real.properties.data() + stress_gradient_offset, np);
      }
    else
      operators::tensor_divergence(neighbours, stress_cand, polymer_force);
    for (unsigned int i = 0; i < n_local; ++i)
      polymer_force[i] *= polymer_coefficient;
  }



  void
  Simulation::Implementation::resume(const std::string &path)
  {
    // rank 0 finds and reads the checkpoint and prepares the tables; every
    // rank receives the verdict, so an error is raised on all ranks alike
    const auto &       prm = parameters;
    const std::string &dir = prm.output.directory;
    std::string        chosen, text, error;
    if (rank == 0)
      {
        try
          {
            chosen = checkpoint::resolve(path);
            std::ifstream in(chosen + "/state.txt");
            std::stringstream buffer;
            buffer << in.rdbuf();
            text = buffer.str();
          }
        catch (const std::exception &e)
          {
            error = e.what();
          }
      }
    error = Utilities::MPI::broadcast(communicator, error, 0);
    AssertThrow(error.empty(), ExcMessage(error));
    chosen = Utilities::MPI::broadcast(communicator, chosen, 0);
    text   = Utilities::MPI::broadcast(communicator, text, 0);
    const checkpoint::State state = checkpoint::State::from_text(text, chosen + "/state.txt");

    std::vector<std::pair<std::string, unsigned int>> fields;
    for (const auto &f : layout.fields)
      fields.emplace_back(f.name, f.n_components);
    const auto describe = [](const std::vector<std::pair<std::string, unsigned int>> &list) {
      std::string out;
      for (const auto &f : list)
        out += (out.empty() ? "" : ", ") + f.first + "(" + std::to_string(f.second) + ")";
      return out;
    };
    AssertThrow(fields == state.fields,
                ExcMessage("Cannot resume from " + chosen + ": it stores the particle fields " +
                           describe(state.fields) + " but " + prm.source + " needs " + describe(fields) +
                           " (a different model, formulation or option set, e.g. 'Time/Scheme': Euler steps without the wall-curvature correction store no pressure gradient); resume with the case that wrote it."));
    AssertThrow(std::abs(state.particle_spacing - dx) <= 1e-12 * dx,
                ExcMessage("Cannot resume from " + chosen + ": it was written with 'Particle spacing' " +
                           std::to_string(state.particle_spacing) + ", but " + prm.source + " has " +
                           std::to_string(dx) + " (subsection Discretisation)."));

    particles->load(chosen + "/particles");
    AssertThrow(particles->n_global_particles() == state.n_particles,
                ExcMessage("Cannot resume from " + chosen + ": it holds " +
                           std::to_string(particles->n_global_particles()) + " particles, its state says " +
                           std::to_string(state.n_particles) + "."));

    time                 = state.time;
    step                 = state.step;
    last_dt              = state.last_dt;
    output_counter       = state.output_counter;
    last_output_step     = state.last_output_step;
    next_output_time     = state.next_output_time;
    max_linf_error       = state.max_linf_error;
    n_structure_rebuilds = state.n_structure_rebuilds;
    wall_offset          = state.wall_seconds;
    pvd_records          = state.pvd_records;
    last_checkpoint_step = step;

    // statistics.csv and errors.csv continue from the rows of the checkpoint:
    // rows written after it (by the run that died) are cut off; when
    // resuming into another output directory the rows are copied over
    if (rank == 0)
      {
        try
          {
            const std::filesystem::path source_dir = std::filesystem::path(chosen).parent_path().parent_path();
            const auto continue_table = [&](const std::string &name, const std::uintmax_t bytes) {
              const std::filesystem::path target = std::filesystem::path(dir) / name;
              const std::filesystem::path source = source_dir / name;
              std::error_code             ec;
              if (std::filesystem::exists(target) && std::filesystem::exists(source) &&
                  std::filesystem::equivalent(target, source, ec))
                {
                  if (std::filesystem::file_size(target) < bytes)
                    throw std::runtime_error(target.string() + " is shorter than when the checkpoint was written");
                  std::filesystem::resize_file(target, bytes);
                }
              else
                {
                  std::ifstream in(source, std::ios::binary);
                  std::string   rows(bytes, '\0');
                  if (!in.read(rows.data(), bytes))
                    throw std::runtime_error("cannot read the first " + std::to_string(bytes) + " bytes of " +
                                             source.string());
                  write_atomically(target.string(), rows);
                }
            };
            continue_table("statistics.csv", state.statistics_bytes);
            statistics.open(dir + "/statistics.csv", std::ios::app);
            if (prm.output.reference_solution != ReferenceSolution::none)
              {
                if (state.errors_bytes > 0)
                  {
                    continue_table("errors.csv", state.errors_bytes);
                    errors.open(dir + "/errors.csv", std::ios::app);
                  }
                else
                  {
                    errors.open(dir + "/errors.csv");
                    errors << "time,velocity_l2_error,velocity_linf_error,kinetic_energy,kinetic_energy_exact\n";
                  }
              }
          }
        catch (const std::exception &e)
          {
            error = std::string("Cannot resume from ") + chosen + ": " + e.what();
          }
      }
    error = Utilities::MPI::broadcast(communicator, error, 0);
    AssertThrow(error.empty(), ExcMessage(error));
    resumed = true;
    pcout << "  resumed from " << (prm.output.test_mode ? std::filesystem::path(chosen).filename().string() : chosen)
          << ": step " << step << ", t = " << time << std::endl;
  }



  bool
  Simulation::Implementation::checkpoint_due()
  {
    const auto &c   = parameters.checkpoint;
    bool        due = c.interval_steps > 0 && step % c.interval_steps == 0;
    if (c.interval_minutes > 0)
      {
        int by_clock = (rank == 0 && wall_clock.wall_time() - last_checkpoint_wall >= 60 * c.interval_minutes) ? 1 : 0;
        by_clock     = Utilities::MPI::broadcast(communicator, by_clock, 0);
        due          = due || by_clock == 1;
      }
    return due;
  }



  void
  Simulation::Implementation::write_checkpoint()
  {
    TimerOutput::Scope scope(*timer, "checkpoint");
    const std::string &dir        = parameters.output.directory;
    const std::string  final_name = checkpoint::directory_name(dir, step);
    const std::string  tmp        = final_name + ".tmp";
    if (rank == 0)
      {
        std::filesystem::remove_all(tmp);
        std::filesystem::create_directories(tmp);
      }
    MPI_Barrier(communicator);
    particles->save(tmp + "/particles");
    MPI_Barrier(communicator);
    if (rank == 0)
      {
        checkpoint::State state;
        state.n_ranks              = Utilities::MPI::n_mpi_processes(communicator);
        state.step                 = step;
        state.time                 = time;
        state.last_dt              = last_dt;
        state.output_counter       = output_counter;
        state.last_output_step     = last_output_step;
        state.next_output_time     = next_output_time;
        state.max_linf_error       = max_linf_error;
        state.n_structure_rebuilds = n_structure_rebuilds;
        state.wall_seconds         = wall_time();
        statistics.flush();
        state.statistics_bytes = std::filesystem::file_size(dir + "/statistics.csv");
        if (errors.is_open())
          {
            errors.flush();
            state.errors_bytes = std::filesystem::file_size(dir + "/errors.csv");
          }
        state.n_particles      = particles->n_global_particles();
        state.particle_spacing = dx;
        for (const auto &f : layout.fields)
          state.fields.emplace_back(f.name, f.n_components);
        state.pvd_records = pvd_records;
        write_atomically(tmp + "/state.txt", state.to_text());
        std::filesystem::copy_file(dir + "/used.prm", tmp + "/used.prm",
                                   std::filesystem::copy_options::overwrite_existing);
        // the rename is the commit point: a directory without .tmp is complete
        std::filesystem::remove_all(final_name);
        std::filesystem::rename(tmp, final_name);
        checkpoint::prune(dir, parameters.checkpoint.keep);
      }
    MPI_Barrier(communicator);
    last_checkpoint_step = step;
    last_checkpoint_wall = wall_clock.wall_time();
    if (!parameters.output.test_mode)
      pcout << "checkpoint written: " << final_name << std::endl;
  }



  std::uint64_t
  Simulation::Implementation::state_hash() const
  {
    const unsigned int np  = layout.n_properties;
    std::uint64_t      sum = 0;
    for (unsigned int i = 0; i < real.n_local; ++i)
      {
        std::uint64_t h = hash_mix(real.id[i]);
        h               = hash_mix(h ^ hash_bits(real.position[i][0]));
        h               = hash_mix(h ^ hash_bits(real.position[i][1]));
        for (unsigned int q = 0; q < np; ++q)
          h = hash_mix(h ^ hash_bits(real.properties[std::size_t(i) * np + q]));
        sum += h; // order-independent
      }
    std::uint64_t total = 0;
    const int     ierr  = MPI_Allreduce(&sum, &total, 1, MPI_UINT64_T, MPI_SUM, communicator);
    AssertThrowMPI(ierr);
    return total;
  }



  std::vector<std::pair<std::string, std::uint64_t>>
  Simulation::Implementation::field_hashes() const
  {
    const unsigned int np = layout.n_properties;
    std::vector<std::pair<std::string, std::pair<unsigned int, unsigned int>>> fields; // name, (offset, components)
    for (const auto &f : layout.fields)
      fields.push_back({f.name, {f.offset, f.n_components}});
    std::sort(fields.begin(), fields.end());
    std::vector<std::uint64_t> sums(fields.size() + 1, 0);
    for (unsigned int i = 0; i < real.n_local; ++i)
      {
        const std::uint64_t id = hash_mix(real.id[i]);
        sums[0] += hash_mix(hash_mix(id ^ hash_bits(real.position[i][0])) ^ hash_bits(real.position[i][1]));
        for (unsigned int f = 0; f < fields.size(); ++f)
          {
            std::uint64_t h = id;
            for (unsigned int q = 0; q < fields[f].second.second; ++q)
              h = hash_mix(h ^ hash_bits(real.properties[std::size_t(i) * np + fields[f].second.first + q]));
            sums[f + 1] += h;
          }
      }
    std::vector<std::uint64_t> totals(sums.size());
    const int ierr = MPI_Allreduce(sums.data(), totals.data(), sums.size(), MPI_UINT64_T, MPI_SUM, communicator);
    AssertThrowMPI(ierr);
    std::vector<std::pair<std::string, std::uint64_t>> result{{"position", totals[0]}};
    for (unsigned int f = 0; f < fields.size(); ++f)
      result.emplace_back(fields[f].first, totals[f + 1]);
    return result;
  }



  void
  Simulation::Implementation::advance()
  {
    const unsigned int np      = layout.n_properties;
    double             cfl_bound;
    const double       dt      = compute_time_step(cfl_bound);
    const double       support = kernel.support_radius();
    const double       t_new   = time + dt;
    last_dt                    = dt;
    // Verlet: weight of the pressure gradient of the step's start (the
    // first step of a run has none and is an Euler step)
    const double start_weight = verlet && step > 0 ? 0.5 : 0.0;
    // the start's acceleration f - grad p^n, which Verlet's positions use
    body_force->set_time(time);
    const auto start_acceleration = [&](const Point2 &x, const double *props) {
      const double *g = props + pressure_gradient_offset;
      const Vector2 f = constant_force ? force_value : Vector2({body_force->value(x, 0), body_force->value(x, 1)});
      return Vector2(f - Vector2({g[0], g[1]}));
    };

    // 1. predicted positions r* = r^n + dt u^n (Verlet: + dt^2/2 (f - grad p^n)), re-binned
    {
      TimerOutput::Scope scope(*timer, "sort and ghosts");
      std::vector<Point2> &x = real.position;
      x.resize(real.n_local);
      // the largest move in units of the background cell width: deal.II's
      // sort drops a particle that lands beyond the neighbouring cells
      // without a trace, so such a step must stop before it. (Half a cell:
      // the handler placed the particle at the last step's r*, which the
      // projection and the shifting moved a little since.)
      const auto cell = particles->cell_width();
      double     cells_moved = 0;
      for (unsigned int i = 0; i < real.n_local; ++i)
        {
          const double *props = &real.properties[std::size_t(i) * np];
          const double *u     = props + velocity_offset;
          Vector2       d     = dt * Vector2({u[0], u[1]});
          if (start_weight != 0)
            d += 0.5 * dt * dt * start_acceleration(x[i], props);
          x[i] += d;
          cells_moved = std::max(cells_moved, std::max(std::abs(d[0]) / cell[0], std::abs(d[1]) / cell[1]));
        }
      cells_moved = Utilities::MPI::max(cells_moved, communicator);
      if (!(cells_moved < 0.5))
        {
          std::ostringstream message;
          message << "A particle would move " << cells_moved << " background cells (width " << cell[0] << " x "
                  << cell[1] << "; at most 0.5 are allowed) in step " << step + 1 << ", t = " << t_new
                  << " (dt = " << dt
                  << "): the time step is too long for the particle speeds (subsection Time: 'CFL coefficient', "
                     "'Viscous coefficient', 'Maximum time step').";
          throw RunFailure(message.str());
        }
      reflect_escapees(x);
      real.properties.resize(std::size_t(real.n_local) * np);
      particles->scatter(x, real.properties);
      particles->sort();
      particles->gather(real);
    }
    const unsigned int n_local = real.n_local;
    const unsigned int n_real  = real.size();
    u_old.resize(n_real);
    for (unsigned int i = 0; i < n_real; ++i)
      u_old[i] = Vector2({real.properties[std::size_t(i) * np + velocity_offset],
                          real.properties[std::size_t(i) * np + velocity_offset + 1]});
    x_old.resize(n_local);
    for (unsigned int i = 0; i < n_local; ++i)
      {
        x_old[i] = real.position[i] - dt * u_old[i];
        // (a position-dependent force is taken at this estimate of r^n, off
        // by dt^2/2 |a|, so x_old is off by about dt^4/4 |a| |grad f|; from
        // the wrapped r*, which assumes a periodic f across periodic sides)
        if (start_weight != 0)
          x_old[i] -= 0.5 * dt * dt * start_acceleration(x_old[i], &real.properties[std::size_t(i) * np]);
      }

    // 2. mirrors, periodic images, neighbour lists, corrections
    {
      TimerOutput::Scope scope(*timer, "mirrors");
      candidates.reset(real.position, real.id, n_local);
      body_force->set_time(t_new);
      mirrors::add_mirrors(*geometry, support, t_new,
                           [&](const Point2 &x) {
                             if (constant_force)
                               return force_value;
                             return Vector2({body_force->value(x, 0), body_force->value(x, 1)});
                           },
                           candidates);
      if (wall_curvature)
        correct_wall_mirrors(t_new);
      Point2 lo, hi;
      if (candidates.owned_bounding_box(support, lo, hi))
        mirrors::add_periodic_images(*geometry, lo, hi, candidates);
      n_mirrors = candidates.size() - n_real;
    }
    {
      TimerOutput::Scope scope(*timer, "neighbour lists");
      // the shifting's concentration gradient is formed with the pairs
      if (parameters.shifting.enable)
        {
          concentration_gradient.tensile_coefficient = parameters.shifting.tensile_coefficient;
          concentration_gradient.tensile_exponent    = parameters.shifting.tensile_exponent;
          concentration_gradient.reference_value     = kernel.value(dx);
        }
      neighbours.build(candidates, kernel, volume, parameters.shifting.enable ? &concentration_gradient : nullptr);
    }
    // grad u^n: for the ALE term u_s . grad u and for the polymer update
    const bool ale                    = parameters.physics.ale_correction && parameters.shifting.enable;
    const bool need_velocity_gradient = ale || viscoelastic;
    {
      TimerOutput::Scope scope(*timer, "corrections");
      // The viscous Laplacian's weights are stored only if the PPE uses them;
      // otherwise they are applied to u^n as they are formed.
      if (same_laplacian)
        operators::compute_corrections(neighbours, laplacian_type, h, parameters.discretisation.morris_regulariser,
                                       nullptr, nullptr, nullptr, parameters.discretisation.gradient_weight);
      else
        {
          // the velocity gradient of u^n (ALE term, polymer update) in the same pass
          candidates.expand_velocity(u_old, u_cand);
          operators::compute_corrections(neighbours, laplacian_type, h, parameters.discretisation.morris_regulariser,
                                         &u_cand, &lap_u, need_velocity_gradient ? &grad_u : nullptr,
                                         parameters.discretisation.gradient_weight);
        }
    }

    // 3. shifting displacement from the r* configuration
    {
      TimerOutput::Scope scope(*timer, "shifting");
      delta_r.assign(n_local, Vector2());
      double local_max = 0;
      if (parameters.shifting.enable)
        {
          const auto & s    = parameters.shifting;
          // 'advective': the shift per step in proportion to dt / dt_CFL (at
          // most 1), so that the shifting per unit time does not grow where
          // the viscous or another limit makes the steps shorter
          const double D = s.coefficient * h * h *
                           (s.diffusion == ShiftingDiffusion::advective ? std::min(1.0, dt / cfl_bound) : 1.0);
          const double limit = s.maximum_shift * h;
          for (unsigned int i = 0; i < n_local; ++i)
            {
              // grad C, formed by the neighbour search
              Vector2      dr  = -D * concentration_gradient.value[i];
              const double len = dr.norm();
              if (len > limit)
                dr *= limit / len;
              delta_r[i] = dr;
              local_max  = std::max(local_max, dr.norm());
            }
        }
      max_shift = Utilities::MPI::max(local_max, communicator);
    }

    // 4. predictor u* = u^n + dt nu lap u^n (+ u_s . grad u^n)
    {
      TimerOutput::Scope scope(*timer, "operators");
      // (without the same Laplacian, the corrections' pass formed both)
      if (same_laplacian)
        {
          candidates.expand_velocity(u_old, u_cand);
          if (need_velocity_gradient)
            operators::laplacian_and_velocity_gradient(neighbours, u_cand, lap_u, grad_u);
          else
            operators::laplacian(neighbours, u_cand, lap_u);
        }
      u_star.resize(n_real);
      if (viscoelastic)
        {
          // the polymer update has its own section: nested sections would
          // count its time twice in the sum of the sections
          timer->leave_subsection("operators");
          try
            {
              update_polymer_stress(dt);
            }
          catch (...)
            {
              timer->enter_subsection("operators"); // for the scope's exit
              throw;
            }
          timer->enter_subsection("operators");
        }
      for (unsigned int i = 0; i < n_local; ++i)
        {
          u_star[i] = u_old[i] + dt * momentum_viscosity * lap_u[i];
          if (viscoelastic)
            u_star[i] += dt * polymer_force[i];
          if (ale)
            u_star[i] += grad_u[i] * delta_r[i];
        }
      particles->update_ghosts(u_star);
      candidates.expand_velocity(u_star, u_cand);
      operators::divergence(neighbours, u_cand, div_u);
      for (unsigned int i = 0; i < n_local; ++i)
        div_u[i] /= dt;
    }

    // 5. pressure Poisson equation
    pressure.resize(n_real);
    for (unsigned int i = 0; i < n_local; ++i)
      pressure[i] = extrapolate_pressure ? 2 * real.properties[std::size_t(i) * np + pressure_offset] -
                                             real.properties[std::size_t(i) * np + previous_pressure_offset] :
                                           real.properties[std::size_t(i) * np + pressure_offset];
    // the PPE's weights: the viscous Laplacian's, or Morris weights formed during the assembly
    operators::LaplacianWeights pressure_weights;
    if (same_laplacian)
      pressure_weights.stored = &neighbours.L;
    else
      pressure_weights.morris_eta_h2 = parameters.discretisation.morris_regulariser * h * h;
    last_solve = pressure_solver.solve(neighbours, pressure_weights, candidates, real.row, real.id, div_u, !geometry->has_open_patches(),
                                       pressure, *timer);
    n_structure_rebuilds += last_solve.structure_rebuilt ? 1 : 0;
    if (!last_solve.converged)
      {
        std::ostringstream message;
        message << "pressure solve did not converge at step " << step + 1 << ", t = " << t_new << ": "
                << last_solve.iterations << " iterations, relative residual " << last_solve.residual
                << " > tolerance " << parameters.pressure_solver.tolerance;
        // the residual is global: every rank decides alike
        if (parameters.pressure_solver.on_failure != OnNonConvergence::warn)
          throw RunFailure(message.str() + " (subsection Pressure solver: 'Tolerance', 'Maximum iterations', "
                                           "'On non-convergence = warn' to continue)");
        pcout << "Warning: " << message.str() << std::endl;
      }

    // 6. projection u^{n+1} = u* + dt (f - grad p) (Verlet: the mean of grad p^n and grad p^{n+1}), positions
    {
      TimerOutput::Scope scope(*timer, "operators");
      particles->update_ghosts(pressure, 1);
      candidates.expand_pressure(pressure, p_cand);
      operators::gradient(neighbours, p_cand, grad_p);
      body_force->set_time(t_new);
      unsigned int bad_id = std::numeric_limits<unsigned int>::max();
      for (unsigned int i = 0; i < n_local; ++i)
        {
          const Vector2 f = constant_force ? force_value :
                                             Vector2({body_force->value(real.position[i], 0),
                                                      body_force->value(real.position[i], 1)});
          double *      props = &real.properties[std::size_t(i) * np];
          // (Verlet: grad p^n is still in the properties; it is replaced by grad p^{n+1} below)
          const Vector2 grad_p_start =
            start_weight == 0 ? Vector2() :
                                Vector2({props[pressure_gradient_offset], props[pressure_gradient_offset + 1]});
          // (with start_weight = 0 the Euler step, bitwise: 1 * g = g and x - 0 = x)
          const Vector2 u_new =
            u_star[i] + dt * (f - (1 - start_weight) * grad_p[i] - start_weight * grad_p_start);
          if (!(std::isfinite(u_new[0]) && std::isfinite(u_new[1]) && std::isfinite(pressure[i])))
            bad_id = std::min(bad_id, real.id[i]);
          real.position[i] = x_old[i] + 0.5 * dt * (u_old[i] + u_new) + delta_r[i];
          // stored wrapped, as the particle handler holds it, so that a run
          // resumed from a checkpoint continues from identical numbers
          geometry->wrap(real.position[i]);
          props[velocity_offset]       = u_new[0];
          props[velocity_offset + 1]   = u_new[1];
          if (extrapolate_pressure)
            props[previous_pressure_offset] = props[pressure_offset];
          props[pressure_offset]       = pressure[i];
          if (store_pressure_gradient)
            {
              props[pressure_gradient_offset]     = grad_p[i][0];
              props[pressure_gradient_offset + 1] = grad_p[i][1];
            }
        }
      bad_id = Utilities::MPI::min(bad_id, communicator);
      if (bad_id != std::numeric_limits<unsigned int>::max())
        throw RunFailure("Non-finite velocity or pressure at step " + std::to_string(step + 1) + ", t = " +
                         std::to_string(t_new) + ", first at particle id " + std::to_string(bad_id) + ".");
      real.position.resize(n_local);
      real.properties.resize(std::size_t(n_local) * np);
      real.n_ghost = 0;
      particles->scatter(real.position, real.properties);
    }
    time = t_new;
    ++step;
    if (step == 1 && !parameters.output.test_mode)
      {
        // halo size and traffic of every rank in the first step (read by benchmarks/performance.py)
        const auto         g      = particles->ghost_statistics();
        const auto         ghosts = Utilities::MPI::gather(communicator, g.n_ghost);
        const auto         bytes  = Utilities::MPI::gather(communicator, g.gather_bytes_sent + g.update_bytes_sent);
        std::ostringstream line;
        line << "ghost exchange: ghosts=";
        for (const auto n : ghosts)
          line << ' ' << n;
        line << ", bytes per step=";
        for (const auto n : bytes)
          line << ' ' << n;
        pcout << line.str() << std::endl;
      }
  }



  void
  Simulation::Implementation::write_statistics_row(const double wall)
  {
    const unsigned int np = layout.n_properties;
    double             ke = 0, umax = 0;
    for (unsigned int i = 0; i < real.n_local; ++i)
      {
        const double *u  = &real.properties[std::size_t(i) * np + velocity_offset];
        const double  u2 = u[0] * u[0] + u[1] * u[1];
        ke += 0.5 * volume * u2;
        umax = std::max(umax, u2);
      }
    ke   = Utilities::MPI::sum(ke, communicator);
    umax = std::sqrt(Utilities::MPI::max(umax, communicator));
    const unsigned int n = particles->n_global_particles();
    if (rank == 0)
      {
        statistics << step << ',' << std::setprecision(10) << time << ',' << last_dt << ',' << n << ','
                   << last_solve.iterations << ',' << std::setprecision(4) << last_solve.residual << ','
                   << std::setprecision(10) << ke << ',' << umax << ',' << std::setprecision(4) << max_shift << ','
                   << n_mirrors << ',' << std::setprecision(6) << wall;
        if (viscoelastic)
          statistics << ',' << std::setprecision(8) << max_trace << ',' << min_eigenvalue;
        statistics << '\n';
        statistics.flush();
      }
    if (step % parameters.output.progress_interval == 0 && !parameters.output.test_mode)
      pcout << "step " << std::setw(7) << step << "  t = " << std::setprecision(6) << std::setw(10) << time
            << "  dt = " << std::setprecision(4) << last_dt << "  particles " << n << "  ppe " << last_solve.iterations
            << " (" << std::setprecision(2) << last_solve.residual << ")  wall " << std::setprecision(4) << wall
            << " s" << std::endl;
  }



  void
  Simulation::Implementation::write_output()
  {
    TimerOutput::Scope scope(*timer, "output");
    const auto &       prm = parameters;
    if (prm.output.write_particles && prm.output.particle_format == ParticleFormat::hdf5)
      {
        pvd_records.emplace_back(time, particles->write_hdf5(prm.output.directory, output_counter));
        if (rank == 0)
          particles->write_xdmf(prm.output.directory + "/solution.xdmf", pvd_records);
      }
    else if (prm.output.write_particles)
      {
        const std::string pvtu = particles->write_output(prm.output.directory, output_counter);
        pvd_records.emplace_back(time, pvtu);
        if (rank == 0)
          {
            std::ostringstream pvd;
            DataOutBase::write_pvd_record(pvd, pvd_records);
            write_atomically(prm.output.directory + "/solution.pvd", pvd.str());
          }
      }
    ++output_counter;
    last_output_step = step;

    if (prm.output.reference_solution != ReferenceSolution::none)
      {
        const unsigned int np = layout.n_properties;
        double             e2 = 0, a2 = 0, emax = 0, amax = 0, ke = 0, ke_exact = 0;
        const double       y0 = geometry->lower()[1];
        const double       H  = geometry->upper()[1] - y0;
        // wall speeds along x of the bottom and top walls (plane Couette)
        double ub = 0, ut = 0;
        for (const auto &patch : geometry->get_patches())
          if (patch.type == PatchType::wall && std::abs(patch.tangent()[1]) < 1e-12)
            {
              const Point2 mid = patch.a + 0.5 * (patch.b - patch.a);
              const double speed = patch.tangential_velocity(mid, time) * patch.tangent()[0];
              if (std::abs(mid[1] - y0) < 1e-12)
                ub = speed;
              else
                ut = speed;
            }
        // the y-independent part of the Oldroyd-B series, once per output
        std::unique_ptr<analytic::WatersKingModes> waters_king;
        if (prm.output.reference_solution == ReferenceSolution::waters_king)
          waters_king = std::make_unique<analytic::WatersKingModes>(time, H, prm.physics.reynolds_number(),
                                                                     prm.physics.weissenberg_number(),
                                                                     prm.physics.viscosity_ratio);
        for (unsigned int i = 0; i < real.n_local; ++i)
          {
            const Point2 &x = real.position[i];
            const double *u = &real.properties[std::size_t(i) * np + velocity_offset];
            Vector2       ua;
            if (prm.output.reference_solution == ReferenceSolution::taylor_green)
              ua = analytic::taylor_green(x, time, viscosity);
            else if (prm.output.reference_solution == ReferenceSolution::poiseuille)
              ua[0] = analytic::poiseuille(x[1], time, y0, H, force_value[0], viscosity);
            else if (prm.output.reference_solution == ReferenceSolution::waters_king)
              ua[0] = waters_king->velocity(x[1], y0, H, force_value[0]);
            else
              ua[0] = analytic::plane_couette(x[1], time, y0, H, ub, ut, viscosity);
            const Vector2 err = Vector2({u[0], u[1]}) - ua;
            e2 += err.norm_square();
            a2 += ua.norm_square();
            emax = std::max(emax, err.norm());
            amax = std::max(amax, ua.norm());
            ke += 0.5 * volume * (u[0] * u[0] + u[1] * u[1]);
            ke_exact += 0.5 * volume * ua.norm_square();
          }
        e2       = Utilities::MPI::sum(e2, communicator);
        a2       = Utilities::MPI::sum(a2, communicator);
        emax     = Utilities::MPI::max(emax, communicator);
        amax     = Utilities::MPI::max(amax, communicator);
        ke       = Utilities::MPI::sum(ke, communicator);
        ke_exact = Utilities::MPI::sum(ke_exact, communicator);
        // relative errors, absolute ones while the analytic field is still zero
        const bool   at_rest = amax <= 1e-10;
        const double l2      = at_rest ? std::sqrt(e2 * volume) : std::sqrt(e2 / a2);
        const double linf    = at_rest ? emax : emax / amax;
        if (time > 0)
          max_linf_error = std::max(max_linf_error, linf);
        if (prm.output.test_mode && time > 0)
          pcout << "t = " << std::fixed << std::setprecision(4) << time << std::defaultfloat << std::scientific
                << std::setprecision(1) << "  velocity L2 error " << l2 << "  Linf error " << linf << std::defaultfloat
                << std::endl;
        if (rank == 0)
          {
            errors << std::setprecision(10) << time << ',' << std::setprecision(6)
                   << l2 << ',' << linf << ','
                   << std::setprecision(10) << ke << ',' << ke_exact << '\n';
            errors.flush();
          }
      }
  }



  void
  Simulation::Implementation::balance_load()
  {
    if (!parameters.parallel.load_balancing || Utilities::MPI::n_mpi_processes(communicator) == 1)
      return;
    load_imbalance = particles->load_imbalance();
    if (load_imbalance <= parameters.parallel.imbalance_threshold)
      return;
    const double before = load_imbalance;
    particles->rebalance();
    particles->gather(real);
    load_imbalance = particles->load_imbalance();
    ++n_rebalances;
    pcout << "load balance at step " << step << ": owned particles max/mean " << std::setprecision(4) << before
          << " -> " << load_imbalance << std::setprecision(6) << std::endl;
  }



  void
  Simulation::run()
  {
    auto &      s   = *impl;
    const auto &prm = s.parameters;
    s.timer = std::make_unique<TimerOutput>(s.communicator, s.pcout, TimerOutput::never, TimerOutput::wall_times);
    if (!s.resumed)
      {
        s.next_output_time = 0;
        s.write_statistics_row(0);
        s.write_output();
        s.next_output_time = prm.output.interval;
      }
    const bool checkpointing = prm.checkpoint.interval_steps > 0 || prm.checkpoint.interval_minutes > 0;
    while (s.time < prm.time.end_time * (1 - 1e-12) && (prm.time.maximum_steps == 0 || s.step < prm.time.maximum_steps))
      {
        if (s.step % prm.parallel.balance_interval == 0)
          s.balance_load();
        s.particles->take_snapshot(s.snapshot);
        try
          {
            s.advance();
          }
        catch (const RunFailure &failure)
          {
            // collective: return to the state before this step, keep it, stop
            s.particles->restore_snapshot(s.snapshot);
            s.particles->gather(s.real);
            std::ostringstream where;
            where << "\nThe run stopped at its last good state, step " << s.step << ", t = " << s.time << ":";
            if (s.last_output_step != s.step)
              {
                s.write_output();
                where << " written as output " << s.output_counter - 1 << " ("
                      << (prm.output.write_particles ? s.pvd_records.back().second : std::string("no particle files"))
                      << ")";
              }
            else
              where << " its output was already written";
            s.write_checkpoint();
            where << ", and as checkpoint " << checkpoint::directory_name(prm.output.directory, s.step)
                  << " (resume with --resume after changing the case).";
            throw RunFailure(failure.what() + where.str());
          }
        s.write_statistics_row(s.wall_time());
        if (s.time >= s.next_output_time * (1 - 1e-12))
          {
            s.write_output();
            while (s.next_output_time <= s.time * (1 + 1e-12))
              s.next_output_time += prm.output.interval;
          }
        if (checkpointing && s.checkpoint_due())
          s.write_checkpoint();
      }
    if (checkpointing && prm.checkpoint.at_end && s.last_checkpoint_step != s.step)
      s.write_checkpoint();
    const std::uint64_t hash   = s.state_hash();
    const auto          hashes = s.field_hashes();
    if (prm.output.test_mode)
      s.pcout << "finished: " << s.step << " steps to t = " << s.time << std::endl;
    else
      {
        s.pcout << "finished: " << s.step << " steps to t = " << s.time << " in " << s.wall_time()
                << " s wall time; pressure matrix structure rebuilt in " << s.n_structure_rebuilds << " steps; "
                << "state hash " << std::hex << hash << std::dec << std::endl;
        s.timer->print_summary();
      }
    if (prm.output.error_bound > 0)
      {
        std::ostringstream line;
        line << std::scientific << std::setprecision(1) << "max velocity Linf error " << s.max_linf_error
             << (s.max_linf_error <= prm.output.error_bound ? " <= " : " > ") << "bound " << prm.output.error_bound;
        if (s.max_linf_error > prm.output.error_bound) // global: every rank decides alike
          throw RunFailure("Verification failed: " + line.str() + " (subsection Output, entry 'Error bound')");
        s.pcout << "error check passed: " << line.str() << std::endl;
      }
    const auto wall  = s.timer->get_summary_data(TimerOutput::total_wall_time);
    const auto calls = s.timer->get_summary_data(TimerOutput::n_calls);
    // peak resident memory (VmHWM) of each rank, in bytes
    const auto   memory = Utilities::System::get_memory_stats;
    Utilities::System::MemoryStats stats;
    memory(stats);
    const double peak_rss     = 1024.0 * stats.VmHWM;
    const double peak_rss_sum = Utilities::MPI::sum(peak_rss, s.communicator);
    const double peak_rss_max = Utilities::MPI::max(peak_rss, s.communicator);
    s.load_imbalance          = s.particles->load_imbalance();
    if (s.rank == 0)
      {
        std::ostringstream csv;
        csv << "section,calls,wall_seconds\n";
        for (const auto &entry : wall)
          csv << entry.first << ',' << calls.at(entry.first) << ',' << entry.second << '\n';
        std::ostringstream summary;
        summary << std::setprecision(12) << "quantity,value\n"
                << "ranks," << Utilities::MPI::n_mpi_processes(s.communicator) << '\n'
                << "steps," << s.step << '\n'
                << "particles," << s.particles->n_global_particles() << '\n'
                << "wall_seconds," << s.wall_time() << '\n'
                << "state_hash," << std::hex << hash << std::dec << '\n';
        for (const auto &h : hashes)
          summary << "field_hash_" << h.first << ',' << std::hex << h.second << std::dec << '\n';
        summary
                << "peak_rss_bytes_sum_over_ranks," << peak_rss_sum << '\n'
                << "peak_rss_bytes_max_rank," << peak_rss_max << '\n'
                << "rebalances," << s.n_rebalances << '\n'
                << "load_imbalance," << s.load_imbalance << '\n';
        write_atomically(prm.output.directory + "/run_summary.csv", summary.str());
        write_atomically(prm.output.directory + "/timing.csv", csv.str());
      }
  }
} // namespace veisph
