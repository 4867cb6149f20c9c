// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <veisph/particles/property_layout.h>

#include <algorithm>

namespace veisph
{
  unsigned int
  PropertyLayout::add(const std::string &name, const unsigned int n_components, const bool is_vector,
                      const std::function<void(const Point2 &, double *)> &initial, const Visibility visibility)
  {
    fields.push_back({name, n_components, is_vector, n_properties, initial, visibility});
    n_properties += n_components;
    return fields.back().offset;
  }



  void
  PropertyLayout::add_derived(const std::string &name, const unsigned int n_components, const bool is_vector,
                              const Evaluator &evaluate)
  {
    derived_fields.push_back({name, n_components, is_vector, evaluate});
  }



  std::vector<PropertyLayout::OutputField>
  PropertyLayout::output_fields(const bool with_internal) const
  {
    std::vector<OutputField> result;
    for (const auto &field : fields)
      if (with_internal || field.visibility == Visibility::output)
        {
          const unsigned int offset = field.offset, n = field.n_components;
          result.push_back({field.name, n, field.is_vector, [offset, n](const double *properties, double *values) {
                              std::copy(properties + offset, properties + offset + n, values);
                            }});
        }
    for (const auto &field : derived_fields)
      result.push_back({field.name, field.n_components, field.is_vector, field.evaluate});
    return result;
  }



  void
  PropertyLayout::initialise(const Point2 &x, double *properties) const
  {
    for (const auto &field : fields)
      if (field.initial)
        field.initial(x, properties + field.offset);
      else
        std::fill(properties + field.offset, properties + field.offset + field.n_components, 0.0);
  }



  std::vector<std::pair<std::string, unsigned int>>
  PropertyLayout::signature() const
  {
    std::vector<std::pair<std::string, unsigned int>> result;
    for (const auto &field : fields)
      result.emplace_back(field.name, field.n_components);
    return result;
  }
} // namespace veisph
