// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/utilities.h>

#include <veisph/boundary/escapees.h>
#include <veisph/boundary/mirrors.h>
#include <veisph/boundary/wall_curvature.h>
#include <veisph/core/run_failure.h>

#include "simulation_implementation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace veisph
{
  using namespace dealii;

  void
  Simulation::Implementation::advance()
  {
    const TimeStep step_size = choose_time_step(); // 1. time step
    const double   dt        = step_size.dt;
    const double   t_new     = state.time + dt;
    move_and_sort(dt);              // 2. predicted positions, re-binned
    add_boundary_candidates(t_new); // 3. mirrors and periodic images
    build_neighbour_lists();        // 4. neighbour lists
    detect_free_surface();          // 4b. free-surface particles
    compute_corrections();          // 5. Bonet-Lok and Laplacian weights
    compute_shifting(step_size);    // 6. shifting displacement
    compute_viscous_terms();        // 7. lap u^n, grad u^n
    update_polymer_stress(dt);      // 8. conformation, polymer force
    update_temperature(dt);         // 9. temperature, buoyancy mirror pressures
    predict_velocity(dt);           // 10. u*, div u*
    solve_pressure(t_new);          // 11. pressure Poisson equation
    project_and_move(dt, t_new);    // 12. u^{n+1}, r^{n+1}
    state.time = t_new;
    ++state.step;
    if (state.step == 1 && parameters.output.verbosity == Verbosity::detailed && !parameters.output.test_mode)
      report_ghost_exchange();
  }



  TimeStep
  Simulation::Implementation::choose_time_step()
  {
    TimerOutput::Scope scope(*timer, "time step");
    const TimeStep step_size = time_step->compute(real, layout.n_properties, velocity_offset, *body_force, state.time,
                                                  state.step, state.next_output_time);
    state.last_dt            = step_size.dt;
    // Verlet: weight of the pressure gradient of the step's start (the
    // first step of a run has none and is an Euler step)
    start_weight = verlet && state.step > 0 ? 0.5 : 0.0;
    return step_size;
  }



  void
  Simulation::Implementation::move_and_sort(const double dt)
  {
    const unsigned int np = layout.n_properties;
    // the start's acceleration f (+ theta^n e_y) - grad p^n, which Verlet's positions use
    body_force->set_time(state.time);
    const unsigned int theta_offset       = temperature ? temperature->temperature_field() : 0;
    const auto         start_acceleration = [&](const Point2 &x, const double *props) {
      const double *g = props + pressure_gradient_offset;
      Vector2       a = body_force->value(x) - Vector2({g[0], g[1]});
      if (temperature)
        a[1] += props[theta_offset];
      return a;
    };
    {
      TimerOutput::Scope scope(*timer, "sort and ghosts");
      // predicted positions r* = r^n + dt u^n (Verlet: + dt^2/2 (f - grad p^n))
      std::vector<Point2> &x = real.position;
      x.resize(real.n_local);
      // the largest move in units of the background cell width: deal.II's
      // sort drops a particle that lands beyond the neighbouring cells
      // without a trace, so such a step must stop before it. (Half a cell:
      // the handler placed the particle at the last step's r*, which the
      // projection and the shifting moved a little since.)
      const auto cell        = particles->cell_width();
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
                  << cell[1] << "; at most 0.5 are allowed) in step " << state.step + 1 << ", t = " << state.time + dt
                  << " (dt = " << dt
                  << "): the time step is too long for the particle speeds (subsection Time: 'CFL coefficient', "
                     "'Viscous coefficient', 'Maximum time step').";
          throw RunFailure(message.str());
        }
      const unsigned int n_escapees = reflect_escapees(*geometry, kernel.support_radius(), real.n_local, x);
      if (free_surface)
        free_surface->set_escapees(n_escapees);
      real.properties.resize(std::size_t(real.n_local) * np);
      particles->scatter(x, real.properties);
      if (inject_delete_step == state.step + 1)
        particles->delete_particles([](const unsigned int id) { return id % 3 == 0; });
      particles->sort();
      particles->gather(real);
    }
    // (not in a timer section: the recovery of the start state costs a copy)
    // u^n of the real particles; r^n = r* - dt u^n of the owned ones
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
  }



  void
  Simulation::Implementation::add_boundary_candidates(const double t)
  {
    TimerOutput::Scope scope(*timer, "mirrors");
    const double       support = kernel.support_radius();
    candidates.reset(real.position, real.id, real.n_local);
    body_force->set_time(t);
    mirrors::add_mirrors(
      *geometry, support, t, [&](const Point2 &x) { return body_force->value(x); }, candidates);
    if (wall_curvature)
      correct_wall_mirrors(real, layout.n_properties, pressure_gradient_offset, *body_force, viscosity,
                           geometry->get_circles(), candidates, temperature != nullptr,
                           temperature ? temperature->temperature_field() : 0);
    Point2 lo, hi;
    if (candidates.owned_bounding_box(support, lo, hi))
      mirrors::add_periodic_images(*geometry, lo, hi, candidates);
    n_mirrors = candidates.size() - real.size();
  }



  void
  Simulation::Implementation::build_neighbour_lists()
  {
    TimerOutput::Scope scope(*timer, "neighbour lists");
    // the shifting's concentration gradient is formed with the pairs
    neighbours.build(candidates, kernel, volume, shifting->concentration_gradient());
  }



  void
  Simulation::Implementation::detect_free_surface()
  {
    if (!free_surface)
      return;
    TimerOutput::Scope scope(*timer, "free surface");
    free_surface->detect(neighbours, candidates, *particles, real, layout.n_properties);
  }



  void
  Simulation::Implementation::compute_corrections()
  {
    TimerOutput::Scope scope(*timer, "corrections");
    const auto        &d = parameters.discretisation;
    // The viscous Laplacian's weights are stored only if the PPE (or the temperature) uses them;
    // otherwise they are applied to u^n as they are formed, with grad u^n
    // (the ALE term, the polymer update) in the same pass.
    if (store_laplacian)
      operators::compute_corrections(neighbours, laplacian_type, h, d.morris_regulariser, nullptr, nullptr, nullptr,
                                     d.gradient_weight);
    else
      {
        const bool need_velocity_gradient = (parameters.physics.ale_correction && shifting->enabled()) || polymer;
        candidates.expand_velocity(u_old, u_cand);
        operators::compute_corrections(neighbours, laplacian_type, h, d.morris_regulariser, &u_cand, &lap_u,
                                       need_velocity_gradient ? &grad_u : nullptr, d.gradient_weight);
      }
  }



  void
  Simulation::Implementation::compute_shifting(const TimeStep &step_size)
  {
    TimerOutput::Scope scope(*timer, "shifting");
    max_shift = shifting->compute_displacement(step_size.dt, step_size.cfl_bound, real.n_local, delta_r);
    // (max_shift: before the surface particles' normal part is taken out)
    if (free_surface && shifting->enabled())
      free_surface->restrict_shifting(delta_r);
  }



  void
  Simulation::Implementation::compute_viscous_terms()
  {
    // (without stored weights, the corrections' pass formed both)
    if (!store_laplacian)
      return;
    TimerOutput::Scope scope(*timer, "viscous terms");
    candidates.expand_velocity(u_old, u_cand);
    if ((parameters.physics.ale_correction && shifting->enabled()) || polymer)
      operators::laplacian_and_velocity_gradient(neighbours, u_cand, lap_u, grad_u);
    else
      operators::laplacian(neighbours, u_cand, lap_u);
  }



  void
  Simulation::Implementation::update_polymer_stress(const double dt)
  {
    if (!polymer)
      return;
    TimerOutput::Scope scope(*timer, "polymer stress");
    polymer->update(dt, state.step, state.time, candidates, neighbours, grad_u, delta_r, *particles, real);
  }



  void
  Simulation::Implementation::update_temperature(const double dt)
  {
    if (!temperature)
      return;
    TimerOutput::Scope scope(*timer, "temperature");
    temperature->update(dt, state.time, state.step, candidates, neighbours, delta_r, real);
  }



  void
  Simulation::Implementation::solve_viscous(const double dt)
  {
    const unsigned int n_local = real.n_local;
    const bool         ale     = parameters.physics.ale_correction && shifting->enabled();
    // backward Euler: (I - dt nu L) u* = u^n + dt F; Crank-Nicolson:
    // (I - dt/2 nu L) u* = u^n + dt/2 nu L u^n + dt F (F: the explicit forces)
    const bool   crank_nicolson = parameters.time.viscous_scheme == ViscousScheme::crank_nicolson;
    const double weight         = crank_nicolson ? 0.5 : 1.0;
    viscous_rhs.resize(n_local);
    for (unsigned int i = 0; i < n_local; ++i)
      {
        viscous_rhs[i] = u_old[i];
        if (crank_nicolson)
          viscous_rhs[i] += (1 - weight) * dt * momentum_viscosity * lap_u[i];
        if (polymer)
          viscous_rhs[i] += dt * polymer->force()[i];
        if (ale)
          viscous_rhs[i] += grad_u[i] * delta_r[i];
      }
    // The mirrors impose the wall velocity on the unknown of the system, so
    // it must be the velocity of the step's end as far as it is known:
    // u* + dt a with the acceleration a = f^{n+1} (+ theta^n e_y) - <grad p>^n
    // that the projection adds (grad p^n where it is stored, Verlet and the
    // wall-curvature correction). Solved for u* alone, the walls would hold
    // u* = u_w and u^{n+1} = u_w + dt f, a slip of order dt (9% of the
    // centre-line speed in the Poiseuille start-up at dt = 0.0225).
    body_force->set_time(state.time + dt);
    const unsigned int np = layout.n_properties;
    accelerations.resize(n_local);
    for (unsigned int i = 0; i < n_local; ++i)
      {
        Vector2 a = body_force->value(real.position[i]);
        if (temperature)
          a[1] += temperature->start_temperature()[i];
        if (store_pressure_gradient)
          {
            const double *g = &real.properties[std::size_t(i) * np + pressure_gradient_offset];
            a -= Vector2({g[0], g[1]});
          }
        accelerations[i] = dt * a;
        viscous_rhs[i] += accelerations[i];
      }
    // the initial guess: the right-hand side
    u_star.resize(real.size());
    std::copy(viscous_rhs.begin(), viscous_rhs.end(), u_star.begin());
    last_viscous_solve = viscous_solver->solve(neighbours, candidates, real.row, weight * dt * momentum_viscosity,
                                               viscous_rhs, u_star, *timer);
    n_viscous_rebuilds += last_viscous_solve.structure_rebuilt ? 1 : 0;
    for (unsigned int i = 0; i < n_local; ++i)
      u_star[i] -= accelerations[i];
    if (!last_viscous_solve.converged)
      {
        // the residual is global: every rank decides alike
        std::ostringstream message;
        message << "viscous solve did not converge at step " << state.step + 1 << ", t = " << state.time + dt << ": "
                << last_viscous_solve.iterations << " iterations, relative residual " << last_viscous_solve.residual
                << " > tolerance " << parameters.viscous_solver.tolerance
                << " (subsection Viscous solver: 'Tolerance', 'Maximum iterations', 'Method', 'Preconditioner')";
        throw RunFailure(message.str());
      }
  }



  void
  Simulation::Implementation::predict_velocity(const double dt)
  {
    if (viscous_solver)
      solve_viscous(dt);
    TimerOutput::Scope scope(*timer, "prediction");
    const unsigned int n_local = real.n_local;
    // the ALE term u_s . grad u^n of the shifting
    const bool ale = parameters.physics.ale_correction && shifting->enabled();
    u_star.resize(real.size());
    if (!viscous_solver)
      for (unsigned int i = 0; i < n_local; ++i)
        {
          u_star[i] = u_old[i] + dt * momentum_viscosity * lap_u[i];
          if (polymer)
            u_star[i] += dt * polymer->force()[i];
          if (ale)
            u_star[i] += grad_u[i] * delta_r[i];
        }
    particles->update_ghosts(u_star);
    candidates.expand_velocity(u_star, u_cand);
    operators::divergence(neighbours, u_cand, div_u);
    for (unsigned int i = 0; i < n_local; ++i)
      div_u[i] /= dt;
    // the buoyancy theta^n e_y is a body force, added in the projection
    // (u* and its mirrors stay without it): div (theta^n e_y) joins the PPE's right-hand side
    if (temperature)
      for (unsigned int i = 0; i < n_local; ++i)
        div_u[i] += temperature->start_gradient()[i][1];
  }



  void
  Simulation::Implementation::solve_pressure(const double t_new)
  {
    const unsigned int np = layout.n_properties;
    pressure.resize(real.size());
    for (unsigned int i = 0; i < real.n_local; ++i)
      pressure[i] = extrapolate_pressure ? 2 * real.properties[std::size_t(i) * np + pressure_offset] -
                                             real.properties[std::size_t(i) * np + previous_pressure_offset] :
                                           real.properties[std::size_t(i) * np + pressure_offset];
    // the PPE's weights: the viscous Laplacian's, or Morris weights formed during the assembly
    operators::LaplacianWeights pressure_weights;
    if (same_laplacian)
      pressure_weights.stored = &neighbours.L;
    else
      pressure_weights.morris_eta_h2 = parameters.discretisation.morris_regulariser * h * h;
    // p = 0 on the free surface: Dirichlet rows, and no constant to fix once there are any
    const bool surface = free_surface && free_surface->n_surface() > 0;
    last_solve         = pressure_solver.solve(neighbours, pressure_weights, candidates, real.row, real.id, div_u,
                                               !geometry->has_open_patches() && !surface, pressure, *timer,
                                       surface ? &free_surface->flags() : nullptr);
    state.n_structure_rebuilds += last_solve.structure_rebuilt ? 1 : 0;
    if (!last_solve.converged)
      {
        std::ostringstream message;
        message << "pressure solve did not converge at step " << state.step + 1 << ", t = " << t_new << ": "
                << last_solve.iterations << " iterations, relative residual " << last_solve.residual << " > tolerance "
                << parameters.pressure_solver.tolerance;
        // the residual is global: every rank decides alike
        if (parameters.pressure_solver.on_failure != OnNonConvergence::warn)
          throw RunFailure(message.str() + " (subsection Pressure solver: 'Tolerance', 'Maximum iterations', "
                                           "'On non-convergence = warn' to continue)");
        pcout << "Warning: " << message.str() << std::endl;
      }
  }



  void
  Simulation::Implementation::project_and_move(const double dt, const double t_new)
  {
    TimerOutput::Scope scope(*timer, "projection");
    const unsigned int np      = layout.n_properties;
    const unsigned int n_local = real.n_local;
    particles->update_ghosts(pressure, 1);
    candidates.expand_pressure(pressure, p_cand);
    operators::gradient(neighbours, p_cand, grad_p);
    body_force->set_time(t_new);
    unsigned int bad_id = std::numeric_limits<unsigned int>::max();
    // the flow-rate control's sum of the controlled velocity component
    double flow_sum = 0;
    for (unsigned int i = 0; i < n_local; ++i)
      {
        Vector2 f = body_force->value(real.position[i]);
        if (temperature) // the buoyancy theta^n e_y
          f[1] += temperature->start_temperature()[i];
        double *props = &real.properties[std::size_t(i) * np];
        // (Verlet: grad p^n is still in the properties; it is replaced by grad p^{n+1} below)
        const Vector2 grad_p_start = start_weight == 0 ?
                                       Vector2() :
                                       Vector2({props[pressure_gradient_offset], props[pressure_gradient_offset + 1]});
        // (with start_weight = 0 the Euler step, bitwise: 1 * g = g and x - 0 = x)
        const Vector2 u_new = u_star[i] + dt * (f - (1 - start_weight) * grad_p[i] - start_weight * grad_p_start);
        if (!(std::isfinite(u_new[0]) && std::isfinite(u_new[1]) && std::isfinite(pressure[i])))
          bad_id = std::min(bad_id, real.id[i]);
        if (flow_rate)
          flow_sum += u_new[flow_rate->direction()];
        real.position[i] = x_old[i] + 0.5 * dt * (u_old[i] + u_new) + delta_r[i];
        // stored wrapped, as the particle handler holds it, so that a run
        // resumed from a checkpoint continues from identical numbers
        geometry->wrap(real.position[i]);
        props[velocity_offset]     = u_new[0];
        props[velocity_offset + 1] = u_new[1];
        if (extrapolate_pressure)
          props[previous_pressure_offset] = props[pressure_offset];
        props[pressure_offset] = pressure[i];
        if (store_pressure_gradient)
          {
            props[pressure_gradient_offset]     = grad_p[i][0];
            props[pressure_gradient_offset + 1] = grad_p[i][1];
          }
      }
    bad_id = Utilities::MPI::min(bad_id, communicator);
    if (bad_id != std::numeric_limits<unsigned int>::max())
      throw RunFailure("Non-finite velocity or pressure at step " + std::to_string(state.step + 1) +
                       ", t = " + std::to_string(t_new) + ", first at particle id " + std::to_string(bad_id) + ".");
    // (after the last check of the step: a failed step leaves the controller as it was)
    if (flow_rate)
      {
        flow_rate->update(flow_sum, dt, t_new);
        body_force->set_control(flow_rate->force());
      }
    real.position.resize(n_local);
    real.properties.resize(std::size_t(n_local) * np);
    real.n_ghost = 0;
    particles->scatter(real.position, real.properties);
  }



  void
  Simulation::Implementation::report_ghost_exchange() const
  {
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
} // namespace veisph
