// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <veisph/core/input_error.h>
#include <veisph/io/output_parameters.h>

#include <cmath>
#include <filesystem>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  const Selection<ParticleFormat> particle_format_names{{"vtu", ParticleFormat::vtu}, {"hdf5", ParticleFormat::hdf5}};
  const Selection<Verbosity>      verbosity_names{{"quiet", Verbosity::quiet},
                                             {"normal", Verbosity::normal},
                                             {"detailed", Verbosity::detailed}};
  const Selection<ReferenceSolution> reference_solution_names{{"none", ReferenceSolution::none},
                                                              {"taylor green", ReferenceSolution::taylor_green},
                                                              {"poiseuille", ReferenceSolution::poiseuille},
                                                              {"plane couette", ReferenceSolution::plane_couette},
                                                              {"plane couette steady",
                                                               ReferenceSolution::plane_couette_steady},
                                                              {"waters king", ReferenceSolution::waters_king}};



  namespace
  {
    /**
     * The groups of @p text ("a, b; c, d; ..."), each of @p n numbers; an
     * input error of entry @p entry naming the group otherwise.
     */
    std::vector<std::vector<double>>
    parse_groups(const std::string &text, const unsigned int n, const std::string &source, const std::string &entry,
                 const std::string &form)
    {
      std::vector<std::vector<double>> groups;
      for (const auto &group : dealii::Utilities::split_string_list(text, ';'))
        {
          const auto          items = dealii::Utilities::split_string_list(group, ',');
          std::vector<double> values;
          for (const auto &item : items)
            {
              std::size_t end   = 0;
              double      value = 0;
              try
                {
                  value = std::stod(item, &end);
                }
              catch (const std::exception &)
                {
                  end = 0;
                }
              if (end != item.size() || !std::isfinite(value))
                values.clear();
              else
                values.push_back(value);
              if (values.empty())
                break;
            }
          if (values.size() != n)
            input_error(source, "Output", entry,
                        "group " + std::to_string(groups.size() + 1) + " '" + group + "' is not '" + form + "' (" +
                          std::to_string(n) + " numbers separated by commas; groups by ';')");
          groups.push_back(values);
        }
      return groups;
    }
  } // namespace



  void
  OutputParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    {
      prm.declare_entry("Directory", "veisph-run", Patterns::DirectoryName(), "Where the run writes its files.");
      prm.declare_entry("Interval", "0.1", Patterns::Double(0), "Simulated time between outputs.");
      prm.declare_entry("Write particles", "true", Patterns::Bool(),
                        "Write the particles at every output time (see 'Particle format').");
      prm.declare_entry("Internal fields", "false", Patterns::Bool(),
                        "Also write the per-particle state of the method into the particle output: "
                        "previous_pressure (with 'Pressure solver/Initial guess = extrapolated'), pressure_gradient "
                        "(the stored <grad p> of the Verlet step and the wall-curvature correction) and "
                        "stress_gradient_0 to _7 (the gradients of the polymer stress for extrapolated mirror "
                        "stress), where the scene stores them. Off: the output holds what users plot (doc/output.md "
                        "lists the fields). Checkpoints store every field either way.");
      prm.declare_entry("Particle format", "vtu", Patterns::Selection(particle_format_names.pattern()),
                        "vtu: solution-NNNNN.pvtu with one .vtu per rank, listed in solution.pvd (fields in double "
                        "precision, the particle id as an integer). hdf5: one solution-NNNNN.h5 per output time "
                        "written with parallel HDF5, listed in solution.xdmf (open that in ParaView); fields and id "
                        "in single precision, tensor fields as scalar components (conformation_xx, _xy, _yx, _yy). "
                        "Both hold the same fields (doc/output.md).");
      prm.declare_entry("Progress interval", "100", Patterns::Integer(1), "Steps between progress lines.");
      prm.declare_entry("Verbosity", "normal", Patterns::Selection(verbosity_names.pattern()),
                        "quiet: the header, warnings, errors and the final line only. normal: also a progress line "
                        "every 'Progress interval' steps and the table of timer sections. detailed: also the ghost "
                        "exchange per rank (ghost particles and bytes sent per step) after the first step and a line "
                        "for every load-balancing repartition.");
      prm.declare_entry(
        "Probe points", "", Patterns::Anything(),
        "Points where probes.csv records the fields (velocity, pressure and, for viscoelastic "
        "models, the conformation, the polymer stress and N1) interpolated from the particles (doc/output.md), as "
        "'x1, y1; x2, y2; ...'; empty: no probes. Each point must lie in the fluid or on its boundary.");
      prm.declare_entry("Probe interval", "0", Patterns::Double(0),
                        "Simulated time between rows of probes.csv; 0: every step.");
      prm.declare_entry(
        "Sample lines", "", Patterns::Anything(),
        "Straight lines along which lines.csv records the same fields at every output time (see "
        "'Interval'), as 'x0, y0, x1, y1, n; ...': n >= 2 evenly spaced points from (x0, y0) to "
        "(x1, y1), both included; empty: none. Points outside the fluid (and its boundary) are written as nan.");
      prm.declare_entry("Wall forces", "false", Patterns::Bool(),
                        "Add the force the fluid exerts on every wall patch to statistics.csv: wallK_force_x, "
                        "wallK_force_y and wallK_shear (along the patch from its first to its second node), each "
                        "with its pressure, solvent and polymer parts (doc/output.md).");
      prm.declare_entry("Reference solution", "none", Patterns::Selection(reference_solution_names.pattern()),
                        "Analytic solution to compare with at every output time (errors.csv): 'taylor green' (unit "
                        "periodic box), 'poiseuille' (Newtonian start-up between the bottom and top walls, driven "
                        "by the x body force), 'plane couette' (Newtonian start-up between the moving bottom and top "
                        "walls), 'plane couette steady' (the steady linear profile between them, which every "
                        "constitutive model has), 'waters king' (Oldroyd-B channel start-up). A reference that does "
                        "not describe the case (model, geometry, body force) is refused.");
      prm.declare_entry("Error bound", "0", Patterns::Double(0),
                        "If > 0: the run fails unless the velocity L-infinity error (relative to the analytic maximum "
                        "speed) stays at most this at every output time after t = 0.");
      prm.declare_entry("Test mode", "false", Patterns::Bool(),
                        "Deterministic screen output for regression tests: no timings, errors printed to 2 digits.");
    }
    prm.leave_subsection();
  }



  void
  OutputParameters::parse(ParameterHandler &prm, const std::string &source)
  {
    prm.enter_subsection("Output");
    directory                    = prm.get("Directory");
    interval                     = prm.get_double("Interval");
    write_particles              = prm.get_bool("Write particles");
    internal_fields              = prm.get_bool("Internal fields");
    particle_format              = particle_format_names.parse(prm.get("Particle format"));
    progress_interval            = prm.get_integer("Progress interval");
    verbosity                    = verbosity_names.parse(prm.get("Verbosity"));
    reference_solution           = reference_solution_names.parse(prm.get("Reference solution"));
    error_bound                  = prm.get_double("Error bound");
    test_mode                    = prm.get_bool("Test mode");
    probe_interval               = prm.get_double("Probe interval");
    wall_forces                  = prm.get_bool("Wall forces");
    const std::string probe_text = prm.get("Probe points"), line_text = prm.get("Sample lines");
    prm.leave_subsection();
    probe_points.clear();
    for (const auto &xy : parse_groups(probe_text, 2, source, "Probe points", "x, y"))
      probe_points.emplace_back(xy[0], xy[1]);
    sample_lines.clear();
    for (const auto &v : parse_groups(line_text, 5, source, "Sample lines", "x0, y0, x1, y1, n"))
      {
        if (!(v[4] >= 2 && v[4] == std::floor(v[4]) && v[4] <= 10000))
          input_error(source, "Output", "Sample lines",
                      "line " + std::to_string(sample_lines.size() + 1) + " has n = " + number_to_string(v[4]) +
                        " points; n must be a whole number from 2 to 10000");
        sample_lines.push_back({Point2(v[0], v[1]), Point2(v[2], v[3]), static_cast<unsigned int>(v[4])});
      }
    if (error_bound > 0 && reference_solution == ReferenceSolution::none)
      input_error(source, "Output", "Error bound", "needs a 'Reference solution' other than none");
    require_positive(interval, source, "Output", "Interval");
    if (directory.empty())
      input_error(source, "Output", "Directory", "must not be empty");
    const std::string normalised = std::filesystem::path(directory).lexically_normal().string();
    if (normalised == "output" || normalised == "output/")
      input_error(source, "Output", "Directory",
                  "'output' is reserved (deal.II's test harness writes a file of that name); choose another name");
  }
} // namespace veisph
