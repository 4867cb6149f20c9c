// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>
#include <deal.II/base/utilities.h>

#include <veisph/core/case_input.h>
#include <veisph/core/input_error.h>
#include <veisph/core/parameter_manual.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>

namespace veisph
{
  namespace
  {
    using Tree = boost::property_tree::ptree;

    bool
    is_entry(const Tree &node)
    {
      return node.count("value") > 0 && node.count("pattern_description") > 0;
    }

    /** The child of @p node named @p name (an entry if @p entry, else a subsection), or nullptr. */
    const Tree *
    find_child(const Tree &node, const std::string &name, const bool entry)
    {
      for (const auto &child : node)
        if (child.first == name && is_entry(child.second) == entry)
          return &child.second;
      return nullptr;
    }

    /** The names of the entries (or subsections) of @p node. */
    std::vector<std::string>
    child_names(const Tree &node, const bool entries)
    {
      std::vector<std::string> names;
      for (const auto &child : node)
        if (is_entry(child.second) == entries)
          names.push_back(child.first);
      return names;
    }

    std::string
    join(const std::vector<std::string> &path, const std::string &last = "")
    {
      std::string out;
      for (const auto &p : path)
        out += (out.empty() ? "" : "/") + p;
      if (!last.empty())
        out += (out.empty() ? "" : "/") + last;
      return out;
    }

    /** " Did you mean 'X'?" for a name that is not declared, or "" if none is near. */
    std::string
    suggestion(const std::string &name, const std::vector<std::string> &declared)
    {
      const std::string near = nearest_name(name, declared);
      return near.empty() ? "" : " Did you mean '" + near + "'?";
    }

    /**
     * Checks the lines of a case against the declarations, before deal.II
     * reads them, and records where each entry is set.
     */
    class CaseChecker
    {
    public:
      explicit CaseChecker(const Tree &declared)
        : root(declared)
      {}

      /** Check the file @p name (and the files it includes). */
      void
      check_file(const std::string &name)
      {
        std::ifstream in(name);
        if (!in)
          throw InputError("Invalid input: cannot open the case file <" + name + ">");
        std::stringstream text;
        text << in.rdbuf();
        check_text(text.str(), name);
      }

      /** Check the text @p text of the input named @p name. */
      void
      check_text(const std::string &text, const std::string &name)
      {
        std::istringstream lines(text);
        std::string        line, joined;
        unsigned int       number = 0, first = 0;
        bool               continued = false;
        while (std::getline(lines, line))
          {
            ++number;
            if (!continued)
              first = number;
            // a line ending in a backslash continues on the next one (its value is left to deal.II)
            const std::string content = dealii::Utilities::trim(line.substr(0, line.find('#')));
            if (!content.empty() && content.back() == '\\')
              {
                joined += content.substr(0, content.size() - 1) + " ";
                continued = true;
                continue;
              }
            const bool was_continued = continued;
            joined += content;
            check_line(dealii::Utilities::trim(joined), name, first, !was_continued);
            joined.clear();
            continued = false;
          }
        if (!path.empty() && name_depth.empty())
          throw InputError("Invalid input in " + name + ": subsection '" + join(path) +
                           "' is not closed (a line 'end' is missing)");
      }

    private:
      void
      check_line(const std::string &line, const std::string &file, const unsigned int number, const bool check_value)
      {
        if (line.empty())
          return;
        const std::string where   = file + ", line " + std::to_string(number);
        const auto        keyword = [&](const char *word) {
          const std::size_t n = std::strlen(word);
          return line.size() > n && line.compare(0, n, word) == 0 && std::isspace(line[n]);
        };
        const Tree &here = nodes.empty() ? root : *nodes.back();
        if (keyword("subsection"))
          {
            const std::string name = dealii::Utilities::trim(line.substr(10));
            const Tree       *sub  = find_child(here, name, false);
            if (sub == nullptr)
              throw InputError("Invalid input in " + where + ": there is no subsection '" + name + "'" +
                               (path.empty() ? std::string("") : " in subsection '" + join(path) + "'") + "." +
                               suggestion(name, child_names(here, false)) +
                               " (veisph --print-parameters lists every subsection and entry.)");
            path.push_back(name);
            nodes.push_back(sub);
          }
        else if (line == "end")
          {
            if (path.empty())
              throw InputError("Invalid input in " + where + ": 'end' without a subsection to close");
            path.pop_back();
            nodes.pop_back();
          }
        else if (keyword("set"))
          check_set(line.substr(4), where, here, check_value);
        else if (keyword("include"))
          {
            const std::string included = dealii::Utilities::trim(line.substr(8));
            name_depth.push_back(path.size());
            check_file(included);
            name_depth.pop_back();
          }
        else
          throw InputError("Invalid input in " + where + ": <" + line +
                           "> is not a case-file line (expected 'subsection NAME', 'end', 'set ENTRY = VALUE' "
                           "or 'include FILE')");
      }

      void
      check_set(const std::string &assignment, const std::string &where, const Tree &here, const bool check_value)
      {
        const std::size_t eq = assignment.find('=');
        if (eq == std::string::npos)
          throw InputError("Invalid input in " + where + ": <set " + assignment +
                           "> has no '=' (expected 'set ENTRY = VALUE')");
        const std::string name  = dealii::Utilities::trim(assignment.substr(0, eq));
        const std::string value = dealii::Utilities::trim(assignment.substr(eq + 1));
        const Tree       *entry = find_child(here, name, true);
        if (entry == nullptr)
          throw InputError("Invalid input in " + where + ": there is no entry '" + name + "'" +
                           (path.empty() ? std::string(" at the top level") : " in subsection '" + join(path) + "'") +
                           "." + suggestion(name, child_names(here, true)) +
                           " (veisph --print-parameters lists every subsection and entry.)");
        if (check_value)
          check_entry_value(*entry, value, where, join(path), name);
        remember_entry_location(join(path, name), where);
      }

      const Tree               &root;
      std::vector<std::string>  path;
      std::vector<const Tree *> nodes;
      /** The subsection depth at which each included file started. */
      std::vector<std::size_t> name_depth;

    public:
      /** InputError unless @p value matches the pattern of @p entry. */
      static void
      check_entry_value(const Tree &entry, const std::string &value, const std::string &where,
                        const std::string &subsection, const std::string &name)
      {
        const std::string description = entry.get<std::string>("pattern_description");
        if (matches_pattern(description, value))
          return;
        std::string hint;
        std::smatch m;
        if (std::regex_match(description, m, std::regex(R"(\[Selection (.*?) ?\])")))
          {
            std::vector<std::string> choices;
            std::stringstream        list(m[1].str());
            for (std::string choice; std::getline(list, choice, '|');)
              choices.push_back(choice);
            hint = suggestion(value, choices);
          }
        throw InputError("Invalid input in " + where + ", subsection '" + subsection + "', entry '" + name +
                         "': the value <" + value + "> is not allowed; allowed: " + describe_pattern(description) +
                         "." + hint);
      }
    };

    /** The declared entries of @p prm as a tree (deal.II's JSON listing). */
    Tree
    declared_tree(const dealii::ParameterHandler &prm)
    {
      std::stringstream json;
      prm.print_parameters(json, dealii::ParameterHandler::JSON);
      Tree tree;
      boost::property_tree::read_json(json, tree);
      return tree;
    }

    /** deal.II's own report of a parse error, without its exception boilerplate. */
    std::string
    parse_error_text(const dealii::ExceptionBase &e)
    {
      std::ostringstream info;
      e.print_info(info);
      std::string text = info.str();
      // collapse the indentation and line breaks of deal.II's report
      std::string out;
      bool        space = false;
      for (const char c : text)
        if (std::isspace(static_cast<unsigned char>(c)))
          space = !out.empty();
        else
          {
            if (space)
              out += ' ';
            out += c;
            space = false;
          }
      return out;
    }


    /** Check the override "A/B/Entry=value" against the declarations and set it. */
    void
    apply_override(dealii::ParameterHandler &prm, const Tree &declared, const std::string &setting,
                   const std::string &source)
    {
      const std::string where = "--set \"" + setting + "\" (on " + source + ")";
      const auto        eq    = setting.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError("Invalid input in " + where + ": expected \"Subsection/Entry=value\"");
      std::vector<std::string> parts;
      std::stringstream        ss(setting.substr(0, eq));
      for (std::string item; std::getline(ss, item, '/');)
        parts.push_back(dealii::Utilities::trim(item));
      const std::string value = dealii::Utilities::trim(setting.substr(eq + 1));
      const Tree       *node  = &declared;
      for (unsigned int i = 0; i + 1 < parts.size(); ++i)
        {
          const Tree *sub = find_child(*node, parts[i], false);
          if (sub == nullptr)
            throw InputError(
              "Invalid input in " + where + ": there is no subsection '" + parts[i] + "'" +
              (i == 0 ? std::string("") :
                        " in subsection '" + join(std::vector<std::string>(parts.begin(), parts.begin() + i)) + "'") +
              "." + suggestion(parts[i], child_names(*node, false)));
          node = sub;
        }
      const std::vector<std::string> sections(parts.begin(), parts.end() - 1);
      const Tree                    *entry = find_child(*node, parts.back(), true);
      if (entry == nullptr)
        throw InputError(
          "Invalid input in " + where + ": there is no entry '" + parts.back() + "'" +
          (sections.empty() ? std::string(" at the top level") : " in subsection '" + join(sections) + "'") + "." +
          suggestion(parts.back(), child_names(*node, true)));
      CaseChecker::check_entry_value(*entry, value, where, join(sections), parts.back());
      for (const auto &s : sections)
        prm.enter_subsection(s);
      try
        {
          prm.set(parts.back(), value);
        }
      catch (const dealii::ExceptionBase &e)
        {
          // (a value the check above leaves to deal.II)
          throw InputError("Invalid input in " + where + ", subsection '" + join(sections) + "', entry '" +
                           parts.back() + "': " + parse_error_text(e) +
                           " Allowed: " + describe_pattern(entry->get<std::string>("pattern_description")) + ".");
        }
      for (unsigned int i = 0; i < sections.size(); ++i)
        prm.leave_subsection();
      remember_entry_location(join(sections, parts.back()), where);
    }

  } // namespace



  std::string
  nearest_name(const std::string &name, const std::vector<std::string> &candidates)
  {
    const auto lower = [](std::string s) {
      std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
      return s;
    };
    const std::string a = lower(name);
    std::string       best;
    std::size_t       best_distance = std::string::npos;
    for (const auto &candidate : candidates)
      {
        const std::string        b = lower(candidate);
        std::vector<std::size_t> row(b.size() + 1);
        for (std::size_t j = 0; j <= b.size(); ++j)
          row[j] = j;
        for (std::size_t i = 1; i <= a.size(); ++i)
          {
            std::size_t diagonal = row[0];
            row[0]               = i;
            for (std::size_t j = 1; j <= b.size(); ++j)
              {
                const std::size_t above = row[j];
                row[j]                  = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
                diagonal                = above;
              }
          }
        if (row[b.size()] < best_distance)
          {
            best_distance = row[b.size()];
            best          = candidate;
          }
      }
    // a misspelling: at most a third of the letters wrong (and at least one right)
    const std::size_t allowed = std::max<std::size_t>(1, std::max(a.size(), best.size()) / 3);
    return best_distance <= allowed ? best : std::string();
  }



  void
  read_case(dealii::ParameterHandler &prm, const std::string &file, const std::string &text, const std::string &source,
            const std::vector<std::string> &overrides)
  {
    const Tree  declared = declared_tree(prm);
    CaseChecker checker(declared);
    if (file.empty())
      checker.check_text(text, source);
    else
      checker.check_file(file);
    try
      {
        if (file.empty())
          prm.parse_input_from_string(text, source);
        else
          prm.parse_input(file);
      }
    catch (const dealii::ExceptionBase &e)
      {
        // what the checks above do not see (e.g. a continued line's value)
        throw InputError("Invalid input in " + source + ": " + parse_error_text(e));
      }
    for (const auto &o : overrides)
      apply_override(prm, declared, o, source);
  }
} // namespace veisph
