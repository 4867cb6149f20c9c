// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_simulation_parameters_h
#define veisph_simulation_parameters_h

#include <veisph/core/types.h>

#include <array>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace veisph
{
  /**
   * All run-time parameters of a case, grouped by subsection of the .prm
   * file. Each group declares its entries (with defaults, patterns and
   * documentation) and parses them; parse() also checks ranges and
   * cross-entry consistency and throws a message that names the file, the
   * subsection, the entry and what is allowed.
   */
  struct Parameters
  {
    struct Time
    {
      double       end_time            = 1.0;
      double       cfl_coefficient     = 0.2;
      double       viscous_coefficient = 0.2;
      double       force_coefficient   = 0.25;
      double       elastic_coefficient = 0.5;
      double       maximum_speed       = 1e4;
      double       maximum_time_step   = 1.0;
      unsigned int maximum_steps       = 0;
      /** 'euler' (first-order projection) or 'verlet' (velocity-Verlet projection). */
      std::string  scheme              = "verlet";
    } time;

    struct Discretisation
    {
      double       particle_spacing       = 1.0 / 30;
      double       smoothing_length_ratio = 1.3;
      std::string  kernel                 = "quintic";
      std::string  laplacian              = "consistent";
      std::string  pressure_laplacian     = "morris";
      double       morris_regulariser     = 0.01;
      unsigned int cell_width_factor      = 0;
      bool         wall_curvature_correction = true;
      /** 'Least-squares weight = kernel gradient': the consistent Laplacian's fit weighted by -V W'(r)/r. */
      bool         gradient_weight = false;
      /** Pair weights stored in single precision ('Pair weight precision = single'). */
      bool         single_precision_weights = false;
    } discretisation;

    struct Physics
    {
      double      viscosity_ratio   = 1.0;
      double      prandtl_number    = 1.0;
      double      rayleigh_number   = 1.0;
      double      elasticity_number = 0.0;
      std::string model             = "newtonian";
      double      fene_L2           = 100;
      double      ptt_epsilon       = 0.25;
      double      giesekus_alpha    = 0.1;
      double      evss_alpha        = 0;
      std::string formulation       = "log";
      std::string mirror_stress     = "extrapolate";
      std::string body_force        = "0; 0";
      bool        ale_correction    = true;
      bool        ale_conformation_correction = false;
      /** kappa of + kappa lap Psi (or lap A) in the conformation equation. */
      double      conformation_diffusivity = 0;

      /** Re = sqrt(Ra/Pr). */
      double
      reynolds_number() const;
      /** Wi = El Re. */
      double
      weissenberg_number() const;
    } physics;

    struct InitialConditions
    {
      std::string velocity     = "0; 0";
      std::string fluid_region = "1";
    } initial_conditions;

    struct Geometry
    {
      std::vector<Point2>      nodes;
      std::vector<std::string> patch_types;
      std::vector<int>         periodic_partners;
      std::vector<std::string> patch_velocities;
      /** (centre x, centre y, signed radius, angular velocity) per circle. */
      std::vector<std::array<double, 4>> circles;
    } geometry;

    struct PressureSolver
    {
      double       tolerance          = 1e-8;
      unsigned int maximum_iterations = 1000;
      std::string  initial_guess      = "previous";
      std::string  on_failure         = "stop";
      std::string  preconditioner     = "jacobi";
      /** Apply the operator from the neighbour list (true) or as an assembled matrix. */
      bool         matrix_free        = true;
      /**
       * Closed domains (no open patch): "mean" gives the constant mode a
       * finite eigenvalue by a rank-one term, "pin" fixes the pressure of one
       * particle.
       */
      std::string  null_space         = "mean";
      /** Krylov method: "bicgstab", or "cg" where the operator is symmetric. */
      std::string  method             = "bicgstab";
      /** Matrix-free operator: pair weights stored in float (vectors and sums stay double). */
      bool         single_precision_operator = false;
    } pressure_solver;

    struct Shifting
    {
      bool   enable             = true;
      double coefficient        = 0.25;
      double tensile_coefficient = 0.25;
      double tensile_exponent   = 4;
      double maximum_shift      = 0.1;
      /** "fixed": D = C h^2 per step (Lind et al. 2012, the reference); "advective": D = C h^2 min(1, dt / dt_CFL). */
      std::string diffusion     = "fixed";
    } shifting;

    struct Output
    {
      std::string  directory          = "veisph-run";
      double       interval           = 0.1;
      bool         write_particles    = true;
      std::string  particle_format    = "vtu";
      unsigned int progress_interval  = 100;
      std::string  reference_solution = "none";
      double       error_bound        = 0;
      bool         test_mode          = false;
    } output;

    struct Parallel
    {
      /** Repartition the background mesh by particle count when the ranks' loads differ. */
      bool         load_balancing = true;
      /** Steps between load checks. */
      unsigned int balance_interval = 50;
      /** Repartition when max / mean of the owned particles exceeds this. */
      double       imbalance_threshold = 1.05;
    } parallel;

    struct Checkpoint
    {
      /** Steps between checkpoints (0: none by step count). */
      unsigned int interval_steps = 0;
      /** Wall-clock minutes between checkpoints (0: none by wall time). */
      double       interval_minutes = 0;
      /** How many checkpoints to keep (the oldest is removed). */
      unsigned int keep = 2;
      /** Write a checkpoint when the run ends (normally or by a failure). */
      bool         at_end = true;
      /** Checkpoint directory (or output directory) to resume from; empty: start afresh. */
      std::string  resume;
    } checkpoint;

    /** Name of the input (file name or "<default case>") for messages. */
    std::string source = "<input>";

    /** Declare every entry in @p prm. */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read every entry from @p prm and validate. */
    void
    parse(dealii::ParameterHandler &prm, const std::string &source_name);
  };

  /** The embedded default case (a short Newtonian Poiseuille channel). */
  extern const char *default_case_prm;
} // namespace veisph

#endif
