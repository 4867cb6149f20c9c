// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <veisph/core/expression.h>
#include <veisph/core/files.h>
#include <veisph/core/input_error.h>
#include <veisph/core/run_failure.h>
#include <veisph/io/checkpoint.h>
#include <veisph/io/run_summary.h>
#include <veisph/simulation/problem_size.h>

#include "simulation_implementation.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace veisph
{
  using namespace dealii;

  Simulation::Implementation::Implementation(const MPI_Comm comm, const Parameters &prm)
    : communicator(comm)
    , rank(Utilities::MPI::this_mpi_process(comm))
    , pcout(std::cout, rank == 0)
    , parameters(prm)
    , kernel(prm.discretisation.kernel, prm.discretisation.smoothing_length_ratio * prm.discretisation.particle_spacing)
    , pressure_solver(comm, prm.pressure_solver)
    , statistics(comm)
    , output(prm.output)
    , checkpointer(comm, prm.checkpoint, prm.output.directory, prm.output.test_mode)
  {}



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
    const auto        &s  = *impl;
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
    if (prm.rheology.model.is_viscoelastic())
      polymer = std::make_unique<PolymerStress>(communicator, prm.rheology, prm.physics, prm.shifting.enable,
                                                prm.discretisation.morris_regulariser, h);
    momentum_viscosity = polymer ? polymer->solvent_viscosity() : viscosity;
    laplacian_type     = prm.discretisation.laplacian;
    same_laplacian     = prm.discretisation.pressure_laplacian == prm.discretisation.laplacian;
    body_force         = std::make_unique<BodyForce>(prm.physics.body_force);
    shifting           = std::make_unique<Shifting>(communicator, prm.shifting, kernel, dx);

    read_injected_fault();
    geometry = prm.geometry.make_geometry(prm.source);
    geometry->check_resolution(kernel.support_radius(), dx);
    if (prm.flow_rate.enabled())
      flow_rate = std::make_unique<FlowRateControl>(communicator, prm.flow_rate, *geometry, volume, prm.source);
    if (prm.free_surface.enable)
      free_surface = std::make_unique<FreeSurface>(communicator, prm.free_surface, kernel, volume);
    if (prm.temperature.enable)
      temperature = std::make_unique<Temperature>(communicator, prm.temperature, prm.physics, *geometry, kernel, volume,
                                                  prm.physics.ale_correction && shifting->enabled(), dx);
    // the temperature's Laplacian and the implicit viscous step use the viscous term's stored weights
    if (prm.time.viscous_scheme != ViscousScheme::explicit_euler)
      viscous_solver = std::make_unique<ViscousSolver>(communicator, prm.viscous_solver);
    store_laplacian = same_laplacian || temperature || viscous_solver;
    time_step       = std::make_unique<TimeStepControl>(communicator, prm.time, h, viscosity,
                                                  polymer ? polymer->elastic_wave_speed() : 0.0,
                                                  prm.rheology.conformation_diffusivity,
                                                  temperature ? temperature->diffusivity() : 0.0);
    errors          = std::make_unique<ReferenceErrors>(communicator, prm.output, prm.physics, *geometry,
                                               body_force->constant_value()[0], viscosity, volume);

    Probes::check_points(prm.output, *geometry, prm.source);
    prepare_output_directory(original_input, used_parameters);
    declare_fields();
    if (!prm.geometry.circles.empty() || prm.output.wall_forces)
      surface_forces = std::make_unique<SurfaceForces>(communicator, *geometry, kernel, volume, dx, velocity_offset,
                                                       pressure_offset,
                                                       polymer ? prm.physics.viscosity_ratio * viscosity : viscosity,
                                                       polymer.get(), prm.output.wall_forces);
    declare_statistics();
    probes = std::make_unique<Probes>(communicator, prm.output, *geometry, kernel, volume, velocity_offset,
                                      pressure_offset, polymer.get(), prm.source);

    const double clearance    = 0.25 * dx;
    const auto   fluid_region = make_function(prm.initial_conditions.fluid_region, 1);
    const auto   is_fluid     = [&](const Point2 &x) {
      return geometry->in_fluid(x, clearance) && fluid_region->value(x) > 0;
    };
    if (prm.checkpoint.resume.empty())
      check_problem_size(*geometry, dx, estimate_particle_count(*geometry, dx, is_fluid), layout.n_properties,
                         communicator, prm.source);
    particles = std::make_unique<ParticleSystem>(communicator, *geometry, dx, kernel.support_radius(),
                                                 prm.discretisation.cell_width_factor, layout, prm.source);
    if (!prm.checkpoint.resume.empty())
      {
        Checkpointer::Run run = checkpoint_run();
        checkpointer.resume(prm.checkpoint.resume, prm.source, run, pcout);
      }
    else
      {
        // a scene without a free surface must fill its domain (the lattice's empty points are
        // counted only there)
        const auto        in_domain = [&](const Point2 &x) { return geometry->in_fluid(x, clearance); };
        const std::size_t n_empty   = free_surface ? particles->create_lattice(is_fluid) :
                                                     particles->create_lattice(is_fluid, in_domain);
        if (n_empty > 0 && particles->n_global_particles() > 0)
          refuse_partial_fill(n_empty, particles->n_global_particles());
      }
    if (particles->n_global_particles() == 0)
      throw InputError("Invalid input in " + prm.source +
                       ": no fluid particle was created; check 'Initial conditions/Fluid region' and the geometry");

    if (!state.resumed)
      {
        statistics.create(prm.output.directory + "/statistics.csv");
        errors->create(prm.output.directory + "/errors.csv");
      }
    probes->create(
      state.resumed, state.step, state.time,
      state.resumed ?
        std::filesystem::path(checkpoint::resolve(prm.checkpoint.resume)).parent_path().parent_path().string() :
        std::string());

    particles->sort();
    particles->gather(real);
    if (flow_rate)
      {
        // (a resumed run has its controller's state from the checkpoint)
        if (!state.resumed)
          flow_rate->start(real, layout.n_properties, velocity_offset);
        body_force->set_control(flow_rate->force());
      }
    print_header();
    // a resumed run keeps the partition it was saved with (same rank count)
    if (!state.resumed)
      balance_load();
    wall_clock.restart();
    checkpointer.restart_clock(0);
  }



  void
  Simulation::Implementation::read_injected_fault()
  {
    // VEISPH_INJECT_FAULT=delete-particles:S (tests of the failure path only)
    const char *fault = std::getenv("VEISPH_INJECT_FAULT");
    if (fault == nullptr || *fault == 0)
      return;
    const std::string text(fault), prefix("delete-particles:");
    unsigned long     step = 0;
    if (text.compare(0, prefix.size(), prefix) == 0)
      {
        try
          {
            step = std::stoul(text.substr(prefix.size()));
          }
        catch (const std::exception &)
          {
            step = 0;
          }
      }
    if (step == 0)
      throw InputError("Invalid environment variable VEISPH_INJECT_FAULT = '" + text +
                       "': allowed is 'delete-particles:S', S a step number >= 1 (a fault injected for tests)");
    inject_delete_step = static_cast<unsigned int>(step);
    pcout << "VEISPH_INJECT_FAULT: every third particle will be deleted in step " << inject_delete_step << std::endl;
  }



  void
  Simulation::Implementation::refuse_partial_fill(const std::size_t n_empty, const std::size_t n_fluid) const
  {
    const std::size_t  n_domain = n_empty + n_fluid;
    std::ostringstream what;
    what << "'" << parameters.initial_conditions.fluid_region << "' leaves " << n_empty << " of the " << n_domain
         << " lattice points of the domain without fluid (" << std::setprecision(3) << 100.0 * n_empty / n_domain
         << "% of its area), but the scene has no free surface, and nothing would hold the fluid's surface "
            "(the pressure has no condition there). Fill the domain (Fluid region = 1, the geometry's walls "
            "and periodic sides all round), or declare the free surface: 'subsection Free surface', "
            "'set Enable = true'";
    input_error(parameters.source, "Initial conditions", "Fluid region", what.str());
  }



  void
  Simulation::Implementation::prepare_output_directory(const std::string &original_input,
                                                       const std::string &used_parameters)
  {
    // created and tested on rank 0, the verdict shared
    const std::string &dir = parameters.output.directory;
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
    if (ok != 1)
      input_error(parameters.source, "Output", "Directory",
                  "cannot create or write the directory <" + dir + "> " + why);
    if (rank == 0)
      {
        write_atomically(dir + "/original.prm", original_input);
        write_atomically(dir + "/used.prm", used_parameters);
      }
  }



  void
  Simulation::Implementation::declare_fields()
  {
    const auto &prm = parameters;
    // the flow
    const std::shared_ptr<FunctionParser<dim>> initial_velocity = make_function(prm.initial_conditions.velocity, 2);
    velocity_offset = layout.add("velocity", 2, true, [initial_velocity](const Point2 &x, double *u) {
      u[0] = initial_velocity->value(x, 0);
      u[1] = initial_velocity->value(x, 1);
    });
    pressure_offset = layout.add("pressure", 1, false);
    // the pressure solver's initial guess (state of the method: internal)
    extrapolate_pressure = prm.pressure_solver.initial_guess == InitialGuess::extrapolated;
    if (extrapolate_pressure)
      previous_pressure_offset = layout.add("previous_pressure", 1, false, {}, PropertyLayout::Visibility::internal);
    // the wall-curvature correction and the Verlet step (internal: the gradient of the step before)
    neighbours.set_single_precision(prm.discretisation.single_precision_weights);
    wall_curvature = prm.discretisation.wall_curvature_correction &&
                     (prm.geometry.has_walls() || !prm.geometry.circles.empty());
    verlet                  = prm.time.scheme == TimeScheme::verlet;
    store_pressure_gradient = wall_curvature || verlet;
    if (store_pressure_gradient)
      pressure_gradient_offset = layout.add("pressure_gradient", 2, true, {}, PropertyLayout::Visibility::internal);
    // the polymer
    if (polymer)
      polymer->declare_fields(layout);
    // the temperature
    if (temperature)
      temperature->declare_fields(layout);
    // the free surface
    if (free_surface)
      free_surface->declare_fields(layout);
  }



  void
  Simulation::Implementation::declare_statistics()
  {
    statistics.add_integer_column("step", [this]() { return state.step; });
    statistics.add_column("time", 10, [this]() { return state.time; });
    statistics.add_column("dt", 10, [this]() { return state.last_dt; });
    statistics.add_integer_column("particles", [this]() { return particles->n_global_particles(); });
    statistics.add_integer_column("ppe_iterations", [this]() { return last_solve.iterations; });
    statistics.add_column("ppe_residual", 4, [this]() { return last_solve.residual; });
    statistics.add_column("kinetic_energy", 10, [this]() { return kinetic_energy; });
    statistics.add_column("max_speed", 10, [this]() { return max_speed; });
    statistics.add_column("max_shift", 4, [this]() { return max_shift; });
    statistics.add_integer_column("mirrors", [this]() { return n_mirrors; });
    statistics.add_column("wall_seconds", 6, [this]() { return row_wall; });
    // (the columns of optional parts follow the wall time, so that the first 11 keep their places)
    if (viscous_solver)
      {
        statistics.add_integer_column("viscous_iterations", [this]() { return last_viscous_solve.iterations; });
        statistics.add_column("viscous_residual", 4, [this]() { return last_viscous_solve.residual; });
      }
    if (polymer)
      polymer->declare_statistics(statistics);
    if (surface_forces)
      surface_forces->declare_statistics(statistics);
    if (flow_rate)
      flow_rate->declare_statistics(statistics);
    if (temperature)
      temperature->declare_statistics(statistics, real);
    if (free_surface)
      free_surface->declare_statistics(statistics);
  }



  void
  Simulation::Implementation::print_header() const
  {
    const auto &prm   = parameters;
    const auto  cells = particles->n_cells();
    pcout << "veisph: case "
          << (prm.output.test_mode ? std::filesystem::path(prm.source).filename().string() : prm.source) << "\n"
          << "  particles " << particles->n_global_particles();
    if (!prm.output.test_mode)
      pcout << " on " << Utilities::MPI::n_mpi_processes(communicator) << " rank(s)";
    pcout << ", background cells " << cells[0] << " x " << cells[1] << "\n"
          << "  dx = " << dx << ", h = " << h << " (" << Kernel::type_names.name(prm.discretisation.kernel)
          << " kernel, support " << kernel.support_radius() << "), Laplacian "
          << operators::laplacian_names.name(prm.discretisation.laplacian)
          << " (pressure: " << operators::laplacian_names.name(prm.discretisation.pressure_laplacian) << ")\n"
          << "  Re = " << prm.physics.reynolds_number() << ", Wi = " << prm.physics.weissenberg_number()
          << ", beta = " << prm.physics.viscosity_ratio << ", model "
          << ConstitutiveModel::name(prm.rheology.model.type()) << " (kinematic viscosity " << viscosity;
    if (polymer)
      pcout << ", solvent " << momentum_viscosity << ", "
            << conformation_formulation_names.name(prm.rheology.formulation) << " conformation";
    pcout << ")\n";
    if (temperature)
      pcout << "  temperature: Ra = " << prm.physics.rayleigh_number << ", Pr = " << prm.physics.prandtl_number
            << ", diffusivity 1/sqrt(Ra Pr) = " << temperature->diffusivity() << "\n";
    if (free_surface && prm.discretisation.pressure_laplacian == operators::LaplacianType::morris)
      pcout << "  Warning: a free surface with the Morris pressure Laplacian ('Discretisation/Pressure Laplacian'): "
               "it is not exact for linear fields under the surface, where the kernel support is cut off, and the "
               "hydrostatic column blows up with it (doc/cases.md); use 'consistent'\n";
    if (viscous_solver)
      pcout << "  viscous step: " << viscous_scheme_names.name(prm.time.viscous_scheme) << ", "
            << viscous_krylov_method_names.name(prm.viscous_solver.method) << " + "
            << preconditioner_names.name(prm.viscous_solver.preconditioner) << ", tolerance "
            << prm.viscous_solver.tolerance << "\n";
    pcout << "  time step: "
          << time_step->describe_limits(real, layout.n_properties, velocity_offset, *body_force, state.time) << "\n"
          << "  output in " << prm.output.directory << std::endl;
  }



  Checkpointer::Run
  Simulation::Implementation::checkpoint_run()
  {
    return Checkpointer::Run{
      state,   *particles,
      layout,  statistics,
      *errors, output,
      dx,      flow_rate ? flow_rate->checkpoint_scalars() : std::vector<std::pair<std::string, double *>>()};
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
    kinetic_energy = Utilities::MPI::sum(ke, communicator);
    max_speed      = std::sqrt(Utilities::MPI::max(umax, communicator));
    row_wall       = wall;
    if (surface_forces)
      {
        TimerOutput::Scope scope(*timer, "surface forces");
        surface_forces->compute(real, layout.n_properties, state.time);
      }
    statistics.write_row();
    if (probes->enabled())
      {
        TimerOutput::Scope scope(*timer, "probes");
        probes->sample(real, layout.n_properties, state.step, state.time);
      }
    if (state.step % parameters.output.progress_interval == 0 && parameters.output.verbosity != Verbosity::quiet &&
        !parameters.output.test_mode)
      pcout << "step " << std::setw(7) << state.step << "  t = " << std::setprecision(6) << std::setw(10) << state.time
            << "  dt = " << std::setprecision(4) << state.last_dt << "  particles " << particles->n_global_particles()
            << "  ppe " << last_solve.iterations << " (" << std::setprecision(2) << last_solve.residual << ")  wall "
            << std::setprecision(4) << wall << " s" << std::endl;
  }



  void
  Simulation::Implementation::write_output()
  {
    TimerOutput::Scope scope(*timer, "output");
    output.write(*particles, state.time, state.output_counter, rank == 0);
    probes->sample_lines(real, layout.n_properties, state.time);
    ++state.output_counter;
    state.last_output_step = state.step;
    if (errors->enabled())
      errors->evaluate(real, layout.n_properties, velocity_offset, state.time, pcout);
  }



  void
  Simulation::Implementation::write_checkpoint()
  {
    TimerOutput::Scope scope(*timer, "checkpoint");
    Checkpointer::Run  run = checkpoint_run();
    checkpointer.write(run, wall_clock, pcout);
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
    if (parameters.output.verbosity == Verbosity::detailed)
      pcout << "load balance at step " << state.step << ": owned particles max/mean " << std::setprecision(4) << before
            << " -> " << load_imbalance << std::setprecision(6) << std::endl;
  }



  void
  Simulation::Implementation::stop_at_last_good_state(const RunFailure &failure)
  {
    // collective: return to the state before this step, keep it, stop
    particles->restore_snapshot(snapshot);
    particles->gather(real);
    std::ostringstream where;
    where << "\nThe run stopped at its last good state, step " << state.step << ", t = " << state.time << ":";
    if (state.last_output_step != state.step)
      {
        write_output();
        where << " written as output " << state.output_counter - 1 << " ("
              << (parameters.output.write_particles ? output.records.back().second : std::string("no particle files"))
              << ")";
      }
    else
      where << " its output was already written";
    write_checkpoint();
    where << ", and as checkpoint " << checkpoint::directory_name(parameters.output.directory, state.step)
          << " (resume with --resume after changing the case).";
    throw RunFailure(failure.what() + where.str());
  }



  void
  Simulation::Implementation::finish()
  {
    const auto &prm = parameters;
    RunSummary  summary;
    summary.state_hash   = state_hash(real, layout.n_properties, communicator);
    summary.field_hashes = field_hashes(real, layout, communicator);
    if (prm.output.test_mode)
      pcout << "finished: " << state.step << " steps to t = " << state.time << std::endl;
    else
      {
        pcout << "finished: " << state.step << " steps to t = " << state.time << " in " << wall_time()
              << " s wall time; pressure matrix structure rebuilt in " << state.n_structure_rebuilds << " steps; ";
        if (viscous_solver) // (counted since the start or resume of this run)
          pcout << "viscous matrix structure rebuilt in " << n_viscous_rebuilds << " steps; ";
        pcout << "state hash " << std::hex << summary.state_hash << std::dec << std::endl;
        if (prm.output.verbosity != Verbosity::quiet)
          timer->print_summary();
      }
    if (prm.output.error_bound > 0)
      {
        const double       linf = errors->max_linf_error;
        std::ostringstream line;
        line << std::scientific << std::setprecision(1) << "max velocity Linf error " << linf
             << (linf <= prm.output.error_bound ? " <= " : " > ") << "bound " << prm.output.error_bound;
        if (linf > prm.output.error_bound) // global: every rank decides alike
          throw RunFailure("Verification failed: " + line.str() + " (subsection Output, entry 'Error bound')");
        pcout << "error check passed: " << line.str() << std::endl;
      }
    load_imbalance         = particles->load_imbalance();
    summary.steps          = state.step;
    summary.particles      = particles->n_global_particles();
    summary.wall_seconds   = wall_time();
    summary.rebalances     = n_rebalances;
    summary.load_imbalance = load_imbalance;
    write_run_summary(prm.output.directory, summary, *timer, communicator);
  }



  void
  Simulation::run()
  {
    auto       &s   = *impl;
    const auto &prm = s.parameters;
    s.timer = std::make_unique<TimerOutput>(s.communicator, s.pcout, TimerOutput::never, TimerOutput::wall_times);
    if (!s.state.resumed)
      {
        s.state.next_output_time = 0;
        s.write_statistics_row(0);
        s.write_output();
        s.state.next_output_time = prm.output.interval;
      }
    const bool checkpointing = prm.checkpoint.enabled();
    while (s.state.time < prm.time.end_time * (1 - 1e-12) &&
           (prm.time.maximum_steps == 0 || s.state.step < prm.time.maximum_steps))
      {
        // (set-up has balanced step 0 of a new run)
        if (s.state.step % prm.parallel.balance_interval == 0 && (s.state.step > 0 || s.state.resumed))
          s.balance_load();
        s.particles->take_snapshot(s.snapshot);
        try
          {
            s.advance();
          }
        catch (const RunFailure &failure)
          {
            s.stop_at_last_good_state(failure);
          }
        s.write_statistics_row(s.wall_time());
        if (s.state.time >= s.state.next_output_time * (1 - 1e-12))
          {
            s.write_output();
            while (s.state.next_output_time <= s.state.time * (1 + 1e-12))
              s.state.next_output_time += prm.output.interval;
          }
        if (checkpointing && s.checkpointer.due(s.state.step, s.wall_clock.wall_time()))
          s.write_checkpoint();
      }
    if (checkpointing && prm.checkpoint.at_end && s.checkpointer.last_step() != s.state.step)
      s.write_checkpoint();
    s.finish();
  }
} // namespace veisph
