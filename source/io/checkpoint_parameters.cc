// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <veisph/io/checkpoint_parameters.h>

namespace veisph
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  CheckpointParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Checkpoint");
    {
      prm.declare_entry("Interval steps", "0", Patterns::Integer(0),
                        "Write a checkpoint every this many steps (0: not by step count).");
      prm.declare_entry("Interval minutes", "0", Patterns::Double(0),
                        "Write a checkpoint after this many wall-clock minutes since the last one (0: not by wall "
                        "time).");
      prm.declare_entry("Keep", "2", Patterns::Integer(1), "Number of checkpoints kept; older ones are removed.");
      prm.declare_entry("At end", "true", Patterns::Bool(),
                        "When checkpointing is on (an interval > 0), also write one when the run ends or fails. A "
                        "failed run always writes one of its last good state.");
      prm.declare_entry("Resume from", "", Patterns::Anything(),
                        "A checkpoint directory (OUTPUT/checkpoints/step-NNNNNNNNN) or an output directory (its "
                        "latest complete checkpoint is used) to continue from; empty: start from the initial "
                        "conditions. The command-line option --resume DIR sets this.");
    }
    prm.leave_subsection();
  }



  void
  CheckpointParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Checkpoint");
    interval_steps   = prm.get_integer("Interval steps");
    interval_minutes = prm.get_double("Interval minutes");
    keep             = prm.get_integer("Keep");
    at_end           = prm.get_bool("At end");
    resume           = dealii::Utilities::trim(prm.get("Resume from"));
    prm.leave_subsection();
  }
} // namespace veisph
