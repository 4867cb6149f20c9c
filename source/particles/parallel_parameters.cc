// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>

#include <veisph/particles/parallel_parameters.h>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  ParallelParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Parallel");
    {
      prm.declare_entry("Load balancing", "true", Patterns::Bool(),
                        "Repartition the background mesh among the MPI ranks by particle count (a cell weighs "
                        "1 + 16 x its particles) at the start and whenever the load check finds an imbalance.");
      prm.declare_entry("Balance interval", "50", Patterns::Integer(1), "Steps between load checks.");
      prm.declare_entry("Imbalance threshold", "1.05", Patterns::Double(1),
                        "Repartition when (most owned particles on a rank) / (mean per rank) exceeds this.");
    }
    prm.leave_subsection();
  }



  void
  ParallelParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Parallel");
    load_balancing      = prm.get_bool("Load balancing");
    balance_interval    = prm.get_integer("Balance interval");
    imbalance_threshold = prm.get_double("Imbalance threshold");
    prm.leave_subsection();
  }
} // namespace veisph
