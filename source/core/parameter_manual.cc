// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>
#include <deal.II/base/utilities.h>

#include <veisph/core/parameter_manual.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <regex>
#include <sstream>
#include <vector>

namespace veisph
{
  namespace
  {
    /** A bound of a numeric pattern in words ("" for an unbounded side). */
    std::string
    bound(const std::string &value)
    {
      if (value == "MAX_DOUBLE" || value == "-MAX_DOUBLE" || value == "2147483647" || value == "-2147483648")
        return "";
      return value;
    }

    /** "a number" / "an integer" with its range. */
    std::string
    describe_range(const std::string &what, const std::string &low, const std::string &high)
    {
      const std::string lo = bound(low), hi = bound(high);
      if (lo.empty() && hi.empty())
        return what;
      if (hi.empty())
        return what + " >= " + lo;
      if (lo.empty())
        return what + " <= " + hi;
      return what + " from " + lo + " to " + hi;
    }

    /** The parts of a list pattern's description. */
    struct ListPattern
    {
      std::string element;
      std::size_t min_length = 0, max_length = 0;
      std::string separator = ",";
    };

    /** Split @p text at the outermost '<' ... '>' of a list pattern: the element's description. */
    std::string
    list_element(const std::string &text, std::size_t &end)
    {
      const std::size_t open  = text.find('<');
      int               depth = 0;
      for (std::size_t i = open; i < text.size(); ++i)
        {
          depth += text[i] == '<' ? 1 : text[i] == '>' ? -1 : 0;
          if (depth == 0)
            {
              end = i;
              return text.substr(open + 1, i - open - 1);
            }
        }
      end = text.size();
      return text;
    }
  } // namespace



  namespace
  {
    /** The parts of @p d if it describes a list ("[List of <...> of length A...B (inclusive) ...]"). */
    bool
    parse_list(const std::string &d, ListPattern &list)
    {
      if (d.rfind("[List of <", 0) != 0)
        return false;
      std::size_t       end;
      std::smatch       m;
      const std::string element = list_element(d, end);
      const std::string rest    = d.substr(end + 1);
      list.element              = element;
      if (std::regex_search(rest, m, std::regex(R"(separated by <(.*)>)")))
        list.separator = m[1].str();
      if (!std::regex_search(rest, m, std::regex(R"(of length (\d+)\.\.\.(\d+))")))
        return false;
      list.min_length = std::stoull(m[1].str());
      list.max_length = std::stoull(m[2].str());
      return true;
    }
  } // namespace



  bool
  matches_pattern(const std::string &d, const std::string &value)
  {
    ListPattern list;
    if (parse_list(d, list))
      {
        // as deal.II's Patterns::List: split at the separator, trim, and an empty value is an empty list
        std::vector<std::string> parts;
        if (!dealii::Utilities::trim(value).empty())
          parts = dealii::Utilities::split_string_list(value, list.separator);
        if (parts.size() < list.min_length || parts.size() > list.max_length)
          return false;
        for (const auto &part : parts)
          if (!matches_pattern(list.element, part))
            return false;
        return true;
      }
    const auto pattern = dealii::Patterns::pattern_factory(d);
    return pattern && pattern->match(value);
  }



  std::string
  describe_pattern(const std::string &d)
  {
    std::smatch m;
    if (std::regex_match(d, m, std::regex(R"(\[Selection (.*?) ?\])")))
      {
        std::string       names = m[1].str(), out;
        std::stringstream list(names);
        for (std::string name; std::getline(list, name, '|');)
          out += (out.empty() ? "" : ", ") + name;
        return "one of: " + out;
      }
    if (std::regex_match(d, m, std::regex(R"(\[Double (\S+)\.\.\.(\S+) \(inclusive\)\])")))
      return describe_range("a number", m[1].str(), m[2].str());
    if (std::regex_match(d, m, std::regex(R"(\[Integer range (\S+)\.\.\.(\S+) \(inclusive\)\])")))
      return describe_range("an integer", m[1].str(), m[2].str());
    if (d == "[Bool]")
      return "true or false";
    if (d == "[Anything]")
      return "text";
    if (d == "[DirectoryName]")
      return "a directory name";
    ListPattern list;
    if (parse_list(d, list))
      {
        std::string length;
        if (list.min_length == list.max_length)
          length = std::to_string(list.min_length) + " ";
        else if (list.min_length > 0 && list.max_length == 4294967295ULL)
          length = "at least " + std::to_string(list.min_length) + " ";
        return "a list of " + length + "entries separated by '" + list.separator + "', each " +
               describe_pattern(list.element);
      }
    return d;
  }



  namespace
  {
    using Tree = boost::property_tree::ptree;

    /** @p text broken into lines of at most @p width characters, each starting with @p prefix. */
    std::string
    wrap(const std::string &text, const std::string &prefix, const std::size_t width)
    {
      std::istringstream words(text);
      std::string        out, line, word;
      while (words >> word)
        {
          if (!line.empty() && prefix.size() + line.size() + 1 + word.size() > width)
            {
              out += prefix + line + "\n";
              line.clear();
            }
          line += (line.empty() ? "" : " ") + word;
        }
      if (!line.empty())
        out += prefix + line + "\n";
      return out;
    }

    bool
    is_entry(const Tree &node)
    {
      return node.count("value") > 0 && node.count("pattern_description") > 0;
    }

    void
    print_prm(const Tree &node, const std::string &indent, std::ostream &out)
    {
      std::size_t width = 0;
      for (const auto &child : node)
        if (is_entry(child.second))
          width = std::max(width, child.first.size());
      for (const auto &child : node)
        if (is_entry(child.second))
          {
            const Tree &e = child.second;
            out << wrap(e.get<std::string>("documentation"), indent + "# ", 78)
                << wrap("Allowed: " + describe_pattern(e.get<std::string>("pattern_description")) + ".", indent + "# ",
                        78)
                << indent << "set " << child.first << std::string(width - child.first.size(), ' ') << " = "
                << e.get<std::string>("default_value") << "\n\n";
          }
      for (const auto &child : node)
        if (!is_entry(child.second))
          {
            out << indent << "subsection " << child.first << "\n";
            print_prm(child.second, indent + "  ", out);
            out << indent << "end\n\n";
          }
    }

    void
    print_markdown(const Tree &node, const std::string &path, std::ostream &out)
    {
      for (const auto &child : node)
        if (is_entry(child.second))
          {
            const Tree       &e     = child.second;
            const std::string value = e.get<std::string>("default_value");
            out << "- **`" << child.first << "`** = " << (value.empty() ? std::string("(empty)") : "`" + value + "`")
                << " (" << describe_pattern(e.get<std::string>("pattern_description")) << ")  \n"
                << wrap(e.get<std::string>("documentation"), "  ", 100) << "\n";
          }
      for (const auto &child : node)
        if (!is_entry(child.second))
          {
            const std::string name = path.empty() ? child.first : path + "/" + child.first;
            out << "## " << name << "\n\n";
            print_markdown(child.second, name, out);
          }
    }
  } // namespace



  void
  print_manual(const dealii::ParameterHandler &prm, std::ostream &out, const ManualFormat format)
  {
    std::stringstream json;
    prm.print_parameters(json, dealii::ParameterHandler::JSON);
    Tree tree;
    boost::property_tree::read_json(json, tree);
    if (format == ManualFormat::prm)
      {
        out << "# Every entry of a veisph case file with its default value, what is allowed and what it\n"
               "# does. A case file needs only the entries it changes.\n\n";
        print_prm(tree, "", out);
      }
    else
      {
        out << "# Parameters of a case file\n\n"
               "Every entry a case file can set, by subsection, with its default value, what is allowed "
               "and what it\ndoes; a case file sets only the entries it changes (`prm/` has examples). "
               "This page is generated\nby `scripts/make_parameter_doc.sh` from `veisph "
               "--print-parameters=markdown`, and a test keeps it\nin sync with the code.\n\n";
        print_markdown(tree, "", out);
      }
  }
} // namespace veisph
