// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <veisph/core/files.h>
#include <veisph/core/input_error.h>
#include <veisph/rheology/polymer_stress.h>
#include <veisph/simulation/probes.h>
#include <veisph/sph/quadratic_fit.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace veisph
{
  namespace
  {
    /**
     * The header of @p from and its rows whose first column is at most
     * @p last, written to @p to (the same file or the one of another output
     * directory); rows that do not parse (a run killed while writing one)
     * are dropped. If @p from does not exist, @p to gets @p header alone.
     */
    void
    continue_file(const std::string &from, const std::string &to, const double last, const std::string &header)
    {
      std::ifstream in(from);
      if (!in.good())
        {
          write_atomically(to, header);
          return;
        }
      std::ostringstream kept;
      std::string        line;
      for (bool first = true; std::getline(in, line); first = false)
        {
          bool keep = first;
          if (!first)
            try
              {
                std::size_t end   = 0;
                const auto  comma = line.find(',');
                keep              = comma != std::string::npos &&
                       std::stod(line.substr(0, comma), &end) <= last + 1e-9 * std::abs(last) && end == comma;
              }
            catch (const std::exception &)
              {
                keep = false;
              }
          if (keep)
            kept << line << '\n';
        }
      write_atomically(to, kept.str());
    }

    /** Write @p v to @p out, "nan" if it is not finite. */
    void
    write_value(std::ostream &out, const double v)
    {
      if (std::isfinite(v))
        out << v;
      else
        out << "nan";
    }
  } // namespace



  Probes::Probes(const MPI_Comm comm, const OutputParameters &output, const Geometry &geometry, const Kernel &kernel,
                 const double volume, const unsigned int velocity_offset, const unsigned int pressure_offset,
                 const PolymerStress *polymer, const std::string &source)
    : communicator(comm)
    , directory(output.directory)
    , geometry(geometry)
    , kernel(kernel)
    , volume(volume)
    , velocity_offset(velocity_offset)
    , pressure_offset(pressure_offset)
    , polymer(polymer)
    , points(output.probe_points)
    , interval(output.probe_interval)
  {
    names = {"velocity_x", "velocity_y", "pressure"};
    if (polymer)
      names.insert(names.end(), {"conformation_xx", "conformation_xy", "conformation_yy", "polymer_stress_xx",
                                 "polymer_stress_xy", "polymer_stress_yy", "first_normal_stress_difference"});
    check_points(output, geometry, source);
    for (unsigned int k = 0; k < points.size(); ++k)
      {
        if (!in_domain(points[k]))
          input_error(source, "Output", "Probe points",
                      "point " + std::to_string(k + 1) + " (" + number_to_string(points[k][0]) + ", " +
                        number_to_string(points[k][1]) + ") is not in the fluid domain");
      }
    for (unsigned int l = 0; l < output.sample_lines.size(); ++l)
      {
        const SampleLine &line = output.sample_lines[l];
        for (unsigned int k = 0; k < line.n_points; ++k)
          {
            const double f = double(k) / (line.n_points - 1);
            lines.push_back(line.start + f * (line.end - line.start));
            line_of.push_back(l);
            index_on_line.push_back(k);
            distance_on_line.push_back(f * (line.end - line.start).norm());
          }
      }
  }



  void
  Probes::check_points(const OutputParameters &output, const Geometry &geometry, const std::string &source)
  {
    const double eps     = 1e-9 * std::max(1.0, (geometry.upper() - geometry.lower()).norm());
    const auto   outside = [&](const Point2 &x) {
      for (unsigned int d = 0; d < dim; ++d)
        if (!(x[d] >= geometry.lower()[d] - eps && x[d] <= geometry.upper()[d] + eps))
          return true;
      return false;
    };
    const auto where = [](const Point2 &x) {
      return "(" + number_to_string(x[0]) + ", " + number_to_string(x[1]) + ")";
    };
    for (unsigned int k = 0; k < output.probe_points.size(); ++k)
      if (outside(output.probe_points[k]))
        input_error(source, "Output", "Probe points",
                    "point " + std::to_string(k + 1) + " " + where(output.probe_points[k]) +
                      " is not in the fluid domain (it lies outside its bounding box)");
    for (unsigned int l = 0; l < output.sample_lines.size(); ++l)
      for (const Point2 &x : {output.sample_lines[l].start, output.sample_lines[l].end})
        if (outside(x))
          input_error(source, "Output", "Sample lines",
                      "line " + std::to_string(l + 1) + " has the end " + where(x) +
                        " outside the bounding box of the domain");
  }



  bool
  Probes::in_domain(const Point2 &point) const
  {
    // in the fluid or on its boundary: the point or one of four points a
    // hair's breadth away (1e-9 of the domain size) in the fluid
    const double eps = 1e-9 * std::max(1.0, (geometry.upper() - geometry.lower()).norm());
    for (unsigned int k = 0; k < 5; ++k)
      {
        Point2 x = point;
        if (k > 0)
          x[(k - 1) / 2] += (k % 2 == 0 ? eps : -eps);
        geometry.wrap(x);
        if (geometry.in_fluid(x))
          return true;
      }
    return false;
  }



  void
  Probes::create(const bool resumed, const unsigned int step, const double time, const std::string &resumed_from)
  {
    last_time = resumed ? time : -std::numeric_limits<double>::infinity();
    // rank 0 writes; an error is raised on every rank alike
    std::string error;
    if (dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
      try
        {
          const auto start = [&](const std::string &name, const std::string &columns, const bool wanted,
                                 const double last) {
            const std::string file = directory + "/" + name;
            if (!wanted)
              {
                // no stale file of an earlier run in the same directory
                if (!resumed)
                  std::filesystem::remove(file);
                return;
              }
            std::string header = columns;
            for (const auto &n : names)
              header += "," + n;
            header += "\n";
            if (!resumed)
              write_atomically(file, header);
            else
              continue_file(std::filesystem::exists(resumed_from + "/" + name) ? resumed_from + "/" + name : file, file,
                            last, header);
          };
          start("probes.csv", "step,time,probe,x,y", !points.empty(), step);
          start("lines.csv", "time,line,point,s,x,y", !lines.empty(), time);
        }
      catch (const std::exception &e)
        {
          error = std::string("Cannot start probes.csv or lines.csv in ") + directory + ": " + e.what();
        }
    error = dealii::Utilities::MPI::broadcast(communicator, error, 0);
    if (!error.empty())
      throw std::runtime_error(error);
  }



  void
  Probes::particle_values(const double *p, double *q) const
  {
    q[0] = p[velocity_offset];
    q[1] = p[velocity_offset + 1];
    q[2] = p[pressure_offset];
    if (polymer)
      {
        const double *a = p + polymer->conformation_field();
        const auto    t = polymer->stress(a);
        q[3]            = a[0];
        q[4]            = a[1];
        q[5]            = a[3];
        q[6]            = t[0][0];
        q[7]            = t[0][1];
        q[8]            = t[1][1];
        q[9]            = t[0][0] - t[1][1];
      }
  }



  std::vector<double>
  Probes::interpolate(const RealParticles &real, const unsigned int n_properties, const std::vector<Point2> &at) const
  {
    const unsigned int  nq = names.size();
    const QuadraticFit  fit(nq, kernel.smoothing_length());
    const double        r2 = kernel.support_radius() * kernel.support_radius();
    std::vector<double> sums(at.size() * fit.stride(), 0.0), q(nq);
    for (unsigned int i = 0; i < real.n_local; ++i)
      {
        bool have_values = false;
        for (unsigned int k = 0; k < at.size(); ++k)
          {
            Vector2 d = real.position[i] - at[k];
            for (unsigned int c = 0; c < dim; ++c)
              if (geometry.is_periodic(c))
                d[c] -= geometry.period(c) * std::round(d[c] / geometry.period(c));
            if (d.norm_square() >= r2)
              continue;
            if (!have_values)
              particle_values(&real.properties[std::size_t(i) * n_properties], q.data());
            have_values = true;
            fit.add(&sums[k * fit.stride()], d, kernel.value(d.norm()) * volume, q.data());
          }
      }
    dealii::Utilities::MPI::sum(sums, communicator, sums);
    std::vector<double> result(at.size() * nq, std::numeric_limits<double>::quiet_NaN());
    for (unsigned int k = 0; k < at.size(); ++k)
      fit.solve(&sums[k * fit.stride()], &result[k * nq]);
    return result;
  }



  void
  Probes::sample(const RealParticles &real, const unsigned int n_properties, const unsigned int step, const double time)
  {
    if (points.empty())
      return;
    const bool due = interval == 0 ||
                     !(std::floor(time / interval * (1 + 1e-12)) == std::floor(last_time / interval * (1 + 1e-12)));
    if (!due)
      return;
    last_time                     = time;
    const std::vector<double> all = interpolate(real, n_properties, points);
    if (dealii::Utilities::MPI::this_mpi_process(communicator) != 0)
      return;
    std::ofstream out(directory + "/probes.csv", std::ios::app);
    out << std::setprecision(10);
    for (unsigned int k = 0; k < points.size(); ++k)
      {
        out << step << ',' << std::setprecision(12) << time << std::setprecision(10) << ',' << k << ',' << points[k][0]
            << ',' << points[k][1];
        for (unsigned int c = 0; c < names.size(); ++c)
          write_value(out << ',', all[k * names.size() + c]);
        out << '\n';
      }
    AssertThrow(out.good(), dealii::ExcMessage("Could not write " + directory + "/probes.csv"));
  }



  void
  Probes::sample_lines(const RealParticles &real, const unsigned int n_properties, const double time)
  {
    if (lines.empty())
      return;
    const std::vector<double> all = interpolate(real, n_properties, lines);
    if (dealii::Utilities::MPI::this_mpi_process(communicator) != 0)
      return;
    std::ofstream out(directory + "/lines.csv", std::ios::app);
    out << std::setprecision(10);
    for (unsigned int k = 0; k < lines.size(); ++k)
      {
        const bool inside = in_domain(lines[k]);
        out << std::setprecision(12) << time << std::setprecision(10) << ',' << line_of[k] << ',' << index_on_line[k]
            << ',' << distance_on_line[k] << ',' << lines[k][0] << ',' << lines[k][1];
        for (unsigned int c = 0; c < names.size(); ++c)
          write_value(out << ',', inside ? all[k * names.size() + c] : std::numeric_limits<double>::quiet_NaN());
        out << '\n';
      }
    AssertThrow(out.good(), dealii::ExcMessage("Could not write " + directory + "/lines.csv"));
  }
} // namespace veisph
