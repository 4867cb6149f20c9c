// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

// The private state of Simulation, shared by its source files:
// simulation.cc (set-up, the run loop, output and checkpoints) and step.cc
// (one time step). Not installed: include it from those files only.

#ifndef veisph_simulation_simulation_implementation_h
#define veisph_simulation_simulation_implementation_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/function_parser.h>
#include <deal.II/base/timer.h>

#include <veisph/boundary/body_force.h>
#include <veisph/boundary/candidates.h>
#include <veisph/boundary/geometry.h>
#include <veisph/core/run_failure.h>
#include <veisph/core/run_state.h>
#include <veisph/io/checkpointer.h>
#include <veisph/io/output_writer.h>
#include <veisph/io/reference_errors.h>
#include <veisph/io/statistics_table.h>
#include <veisph/particles/particle_system.h>
#include <veisph/pressure/pressure_solver.h>
#include <veisph/pressure/viscous_solver.h>
#include <veisph/rheology/polymer_stress.h>
#include <veisph/simulation/flow_rate_control.h>
#include <veisph/simulation/free_surface.h>
#include <veisph/simulation/parameters.h>
#include <veisph/simulation/probes.h>
#include <veisph/simulation/shifting.h>
#include <veisph/simulation/simulation.h>
#include <veisph/simulation/surface_forces.h>
#include <veisph/simulation/time_step.h>
#include <veisph/sph/kernel.h>
#include <veisph/sph/neighbour_list.h>
#include <veisph/sph/operators.h>
#include <veisph/thermal/temperature.h>

#include <memory>
#include <vector>

namespace veisph
{
  struct Simulation::Implementation
  {
    Implementation(const MPI_Comm comm, const Parameters &prm);

    // set-up (simulation.cc)
    void
    setup(const std::string &original_input, const std::string &used_parameters);
    /** The fault of VEISPH_INJECT_FAULT, if set (tests of the failure path). */
    void
    read_injected_fault();
    /**
     * Refuse a fluid region that leaves @p n_empty lattice points of the
     * domain empty beside its @p n_fluid particles, in a scene without a
     * free surface (nothing would hold the fluid's surface: the pressure has
     * no condition there). Every rank throws the same InputError.
     */
    [[noreturn]] void
    refuse_partial_fill(const std::size_t n_empty, const std::size_t n_fluid) const;
    /** Create the output directory (rank 0; the verdict shared) and write original.prm and used.prm. */
    void
    prepare_output_directory(const std::string &original_input, const std::string &used_parameters);
    /** Every module declares the particle fields it needs. */
    void
    declare_fields();
    /** The columns of statistics.csv, declared by the modules that know their values. */
    void
    declare_statistics();
    /** The run header: case, particles, discretisation, physics. */
    void
    print_header() const;

    // the run (simulation.cc)
    void
    write_statistics_row(const double wall);
    void
    write_output();
    void
    write_checkpoint();
    /** Return to the last good state after @p failure, write it as output and checkpoint, and rethrow. */
    [[noreturn]] void
    stop_at_last_good_state(const RunFailure &failure);
    /** The hashes, the error check and run_summary.csv at the end of a run. */
    void
    finish();
    /**
     * Load check (collective): repartition by particle count if the most
     * loaded rank owns more than the threshold times the mean, then gather.
     */
    void
    balance_load();
    /** Wall time of the run, including the time before a resume. */
    double
    wall_time() const
    {
      return state.wall_offset + wall_clock.wall_time();
    }
    /** The checkpoint parts of this run. */
    Checkpointer::Run
    checkpoint_run();

    // one step (step.cc), in the order advance() calls them
    void
    advance();
    /** 1. The step's time step (and its CFL bound). */
    TimeStep
    choose_time_step();
    /** 2. Predicted positions r*, escapees reflected, re-binned; u^n and r^n recovered. */
    void
    move_and_sort(const double dt);
    /** 3. Wall, corner and circle mirrors and periodic images at time @p t. */
    void
    add_boundary_candidates(const double t);
    /** 4. Neighbour lists (with the shifting's concentration gradient). */
    void
    build_neighbour_lists();
    /** 4b. The free-surface particles of this step (scenes with a free surface; nothing otherwise). */
    void
    detect_free_surface();
    /** 5. Bonet-Lok corrections and Laplacian weights (or the Laplacian of u^n and grad u^n at once). */
    void
    compute_corrections();
    /** 6. The shifting displacement dr. */
    void
    compute_shifting(const TimeStep &step);
    /** 7. lap u^n and grad u^n where the corrections did not form them. */
    void
    compute_viscous_terms();
    /** 8. The conformation update and the polymer force (viscoelastic scenes; nothing otherwise). */
    void
    update_polymer_stress(const double dt);
    /** 9. The temperature update and the buoyancy's mirror pressures (Boussinesq scenes; nothing otherwise). */
    void
    update_temperature(const double dt);
    /**
     * 10. u* = u^n + dt [nu lap u^n + polymer force + theta^n e_y] (+ the ALE
     * term), its ghosts and <div u*>/dt.
     */
    void
    predict_velocity(const double dt);
    /**
     * 10a. The implicit viscous step (before the prediction's section): u* of
     * the owned particles from (I - c nu <lap>) u* = u^n + dt [polymer force]
     * (+ the ALE term; Crank-Nicolson: + dt nu/2 lap u^n), c = dt or dt/2.
     */
    void
    solve_viscous(const double dt);
    /** 11. The pressure Poisson equation. */
    void
    solve_pressure(const double t_new);
    /** 12. u^{n+1} = u* + dt (f - grad p), r^{n+1}, scattered to the particles. */
    void
    project_and_move(const double dt, const double t_new);
    /** The halo size and traffic of every rank, after the first step (read by benchmarks/performance.py). */
    void
    report_ghost_exchange() const;

    // set-up
    MPI_Comm                   communicator;
    unsigned int               rank;
    dealii::ConditionalOStream pcout;
    /** Created when the run starts, so that a failed set-up leaves no timer to finalise. */
    std::unique_ptr<dealii::TimerOutput> timer;
    Parameters                           parameters;
    Kernel                               kernel;
    PressureSolver                       pressure_solver;
    /** The implicit viscous step's solver (nullptr: 'Time/Viscous scheme = explicit'). */
    std::unique_ptr<ViscousSolver> viscous_solver;
    dealii::Timer                  wall_clock;

    // physics
    /** dx, h, V = dx^2; viscosity: the total 1/Re; momentum_viscosity: the predictor's. */
    double                     dx = 0, h = 0, volume = 0, viscosity = 0, momentum_viscosity = 0;
    std::unique_ptr<BodyForce> body_force;
    /** The force that holds the mean velocity ('Flow rate control'; nullptr: none). */
    std::unique_ptr<FlowRateControl> flow_rate;
    std::unique_ptr<Geometry>        geometry;
    /** The polymer stress of a viscoelastic scene (nullptr: Newtonian). */
    std::unique_ptr<PolymerStress> polymer;
    /** The temperature of a Boussinesq scene (nullptr: 'Temperature/Enable = false'). */
    std::unique_ptr<Temperature> temperature;
    /** The free surface of a scene that declares one (nullptr: 'Free surface/Enable = false'). */
    std::unique_ptr<FreeSurface>     free_surface;
    std::unique_ptr<Shifting>        shifting;
    std::unique_ptr<TimeStepControl> time_step;
    operators::LaplacianType         laplacian_type = operators::LaplacianType::consistent;
    /** Whether the PPE uses the viscous Laplacian's weights (then they are stored per pair). */
    bool same_laplacian = false;
    /** Whether the viscous Laplacian's weights are stored per pair (the PPE or the temperature uses them). */
    bool store_laplacian = false;
    /** Whether wall mirrors carry the wall-curvature correction. */
    bool wall_curvature = false;
    /** 'Time/Scheme = verlet': the step uses the pressure gradient of its start. */
    bool verlet = false;

    // the particles and the fields they carry
    PropertyLayout                  layout;
    std::unique_ptr<ParticleSystem> particles;
    unsigned int                    velocity_offset = 0;
    unsigned int                    pressure_offset = 0;
    /** With 'Initial guess = extrapolated': particles also store the pressure of the step before. */
    bool         extrapolate_pressure     = false;
    unsigned int previous_pressure_offset = 0;
    /** Whether particles store their grad p of the last step (wall curvature correction, Verlet). */
    bool         store_pressure_gradient  = false;
    unsigned int pressure_gradient_offset = 0;
    /** The particles at the start of the current step, to return to if it fails. */
    ParticleSnapshot snapshot;
    /**
     * A fault injected for the tests of the failure path (environment
     * variable VEISPH_INJECT_FAULT=delete-particles:S): in step S every
     * third particle is deleted before the re-binning, as deal.II drops
     * particles without a trace. 0: none.
     */
    unsigned int inject_delete_step = 0;

    // the state of the run and what it writes
    RunState                         state;
    StatisticsTable                  statistics;
    std::unique_ptr<ReferenceErrors> errors;
    /** probes.csv and lines.csv ('Output/Probe points', 'Sample lines'). */
    std::unique_ptr<Probes> probes;
    /** Drag, lift and torque of the circles (scenes with circles only). */
    std::unique_ptr<SurfaceForces> surface_forces;
    OutputWriter                   output;
    Checkpointer                   checkpointer;
    unsigned int                   n_rebalances = 0;
    /** max / mean of the owned particles at the last load check. */
    double load_imbalance = 1;

    // the step's data
    RealParticles real;
    CandidateSet  candidates;
    NeighbourList neighbours;
    /** Per step, for statistics.csv. */
    PressureSolver::Result last_solve;
    ViscousSolver::Result  last_viscous_solve;
    /** Steps of this run whose viscous matrix structure was rebuilt (not checkpointed). */
    unsigned int n_viscous_rebuilds = 0;
    double       max_shift          = 0;
    unsigned int n_mirrors          = 0;
    /** Kinetic energy and max |u| of the last statistics row. */
    double kinetic_energy = 0, max_speed = 0;
    double row_wall = 0;
    /** Verlet: the weight of the pressure gradient of the step's start (0: an Euler step). */
    double               start_weight = 0;
    std::vector<Vector2> u_old, u_star, u_cand, delta_r, lap_u, grad_p, viscous_rhs, accelerations;
    std::vector<Matrix2> grad_u;
    std::vector<double>  div_u, pressure, p_cand;
    std::vector<Point2>  x_old;
  };
} // namespace veisph

#endif
