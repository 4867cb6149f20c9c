// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <veisph/io/checkpoint.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

namespace veisph
{
  namespace checkpoint
  {
    namespace
    {
      const char *format_tag = "veisph-checkpoint 1";

      std::string
      hex(const double x)
      {
        char buffer[64];
        std::snprintf(buffer, sizeof(buffer), "%a", x);
        return buffer;
      }

      /** Step number of a complete checkpoint directory name, or -1. */
      long long
      step_of(const std::string &name)
      {
        if (name.size() != 14 || name.rfind("step-", 0) != 0)
          return -1;
        for (unsigned int i = 5; i < name.size(); ++i)
          if (name[i] < '0' || name[i] > '9')
            return -1;
        return std::stoll(name.substr(5));
      }

      /** Complete checkpoints under @p output_directory, oldest first. */
      std::vector<std::pair<long long, std::filesystem::path>>
      list(const std::string &output_directory)
      {
        std::vector<std::pair<long long, std::filesystem::path>> found;
        const std::filesystem::path root = std::filesystem::path(output_directory) / "checkpoints";
        std::error_code             ec;
        if (!std::filesystem::is_directory(root, ec))
          return found;
        for (const auto &entry : std::filesystem::directory_iterator(root))
          {
            const long long s = step_of(entry.path().filename().string());
            if (s >= 0 && std::filesystem::exists(entry.path() / "state.txt"))
              found.emplace_back(s, entry.path());
          }
        std::sort(found.begin(), found.end());
        return found;
      }
    } // namespace



    std::string
    State::to_text() const
    {
      std::ostringstream out;
      out << format_tag << '\n'
          << "n_ranks " << n_ranks << '\n'
          << "step " << step << '\n'
          << "time " << hex(time) << '\n'
          << "last_dt " << hex(last_dt) << '\n'
          << "output_counter " << output_counter << '\n'
          << "last_output_step " << last_output_step << '\n'
          << "next_output_time " << hex(next_output_time) << '\n'
          << "max_linf_error " << hex(max_linf_error) << '\n'
          << "n_structure_rebuilds " << n_structure_rebuilds << '\n'
          << "wall_seconds " << hex(wall_seconds) << '\n'
          << "statistics_bytes " << statistics_bytes << '\n'
          << "errors_bytes " << errors_bytes << '\n'
          << "n_particles " << n_particles << '\n'
          << "particle_spacing " << hex(particle_spacing) << '\n'
          << "fields " << fields.size() << '\n';
      for (const auto &f : fields)
        out << f.first << ' ' << f.second << '\n';
      out << "pvd_records " << pvd_records.size() << '\n';
      for (const auto &r : pvd_records)
        out << hex(r.first) << ' ' << r.second << '\n';
      // (optional on reading: checkpoints of scenes without such state have none)
      if (!scalars.empty())
        {
          out << "scalars " << scalars.size() << '\n';
          for (const auto &v : scalars)
            out << v.first << ' ' << hex(v.second) << '\n';
        }
      out << "end\n";
      return out.str();
    }



    State
    State::from_text(const std::string &text, const std::string &origin)
    {
      std::istringstream in(text);
      std::string        line;

      const auto fail = [&](const std::string &what) {
        throw std::runtime_error("Cannot resume: the checkpoint state " + origin +
                                 " is damaged or from another version (" + what + ")");
      };

      if (!std::getline(in, line) || line != format_tag)
        fail("first line is not '" + std::string(format_tag) + "'");
      std::map<std::string, std::string> value;
      State                              s;

      const auto read_list = [&](const std::string &key, const auto &add) {
        std::string word;
        std::size_t n = 0;
        if (!(in >> word >> n) || word != key)
          fail("expected '" + key + "'");
        std::getline(in, line);
        for (std::size_t i = 0; i < n; ++i)
          {
            if (!std::getline(in, line))
              fail("list '" + key + "' is short");
            const auto space = line.find(' ');
            if (space == std::string::npos)
              fail("bad entry in '" + key + "'");
            add(line.substr(0, space), line.substr(space + 1));
          }
      };
      const char *keys[] = {"n_ranks",
                            "step",
                            "time",
                            "last_dt",
                            "output_counter",
                            "last_output_step",
                            "next_output_time",
                            "max_linf_error",
                            "n_structure_rebuilds",
                            "wall_seconds",
                            "statistics_bytes",
                            "errors_bytes",
                            "n_particles",
                            "particle_spacing"};
      for (const char *key : keys)
        {
          std::string word, v;
          if (!(in >> word >> v) || word != key)
            fail("expected '" + std::string(key) + "'");
          value[key] = v;
        }
      const auto d = [&](const char *k) { return std::strtod(value[k].c_str(), nullptr); };
      const auto u = [&](const char *k) { return static_cast<unsigned int>(std::stoul(value[k])); };

      s.n_ranks              = u("n_ranks");
      s.step                 = u("step");
      s.time                 = d("time");
      s.last_dt              = d("last_dt");
      s.output_counter       = u("output_counter");
      s.last_output_step     = u("last_output_step");
      s.next_output_time     = d("next_output_time");
      s.max_linf_error       = d("max_linf_error");
      s.n_structure_rebuilds = u("n_structure_rebuilds");
      s.wall_seconds         = d("wall_seconds");
      s.statistics_bytes     = std::stoull(value["statistics_bytes"]);
      s.errors_bytes         = std::stoull(value["errors_bytes"]);
      s.n_particles          = u("n_particles");
      s.particle_spacing     = d("particle_spacing");
      read_list("fields", [&](const std::string &a, const std::string &b) {
        s.fields.emplace_back(a, static_cast<unsigned int>(std::stoul(b)));
      });
      read_list("pvd_records", [&](const std::string &a, const std::string &b) {
        s.pvd_records.emplace_back(std::strtod(a.c_str(), nullptr), b);
      });
      if (in.peek() == 's')
        read_list("scalars", [&](const std::string &a, const std::string &b) {
          s.scalars.emplace_back(a, std::strtod(b.c_str(), nullptr));
        });
      if (!(in >> line) || line != "end")
        fail("missing 'end'");
      return s;
    }



    std::string
    directory_name(const std::string &output_directory, const unsigned int step)
    {
      std::ostringstream name;
      name << "step-" << std::setw(9) << std::setfill('0') << step;
      return (std::filesystem::path(output_directory) / "checkpoints" / name.str()).string();
    }



    std::string
    resolve(const std::string &path)
    {
      std::error_code ec;
      if (!std::filesystem::exists(path, ec))
        throw std::runtime_error("Cannot resume: <" + path +
                                 "> does not exist (--resume / subsection Checkpoint, "
                                 "entry 'Resume from': give a checkpoint directory OUTPUT/checkpoints/step-NNNNNNNNN "
                                 "or an output directory)");
      if (std::filesystem::exists(std::filesystem::path(path) / "state.txt"))
        return path;
      const auto found = list(path);
      if (found.empty())
        throw std::runtime_error("Cannot resume: <" + path +
                                 "> is neither a checkpoint directory (no state.txt) nor "
                                 "an output directory with a complete checkpoint under checkpoints/");
      return found.back().second.string();
    }



    void
    prune(const std::string &output_directory, const unsigned int keep)
    {
      const auto found = list(output_directory);
      for (std::size_t i = 0; i + keep < found.size(); ++i)
        std::filesystem::remove_all(found[i].second);
      const std::filesystem::path root = std::filesystem::path(output_directory) / "checkpoints";
      for (const auto &entry : std::filesystem::directory_iterator(root))
        {
          const std::string name = entry.path().filename().string();
          if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0)
            std::filesystem::remove_all(entry.path());
        }
    }
  } // namespace checkpoint
} // namespace veisph
