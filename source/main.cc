// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors
//
// veisph: mpirun -np N veisph [case.prm] [--set "Subsection/Entry=value" ...]

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <veisph/core/case_input.h>
#include <veisph/core/input_error.h>
#include <veisph/core/parameter_manual.h>
#include <veisph/core/run_failure.h>
#include <veisph/io/checkpoint.h>
#include <veisph/simulation/parameters.h>
#include <veisph/simulation/simulation.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

namespace
{
  const char *usage = R"(Usage: mpirun -np N veisph [case.prm] [options]

Runs the case described by case.prm (see prm/ for examples). Without a case
file, runs a small embedded Newtonian Poiseuille case.

Options:
  --help                 print this message and exit
  --print-parameters     print every parameter with its default, what is allowed
                         and its documentation, as a case file, and exit
  --print-parameters=markdown
                         the same as Markdown (doc/parameters.md)
  --set "Sub/Entry=val"  override an entry after reading the file (repeatable;
                         nested subsections as "A/B/Entry=val")
  --resume DIR           continue from a checkpoint: DIR is a checkpoint
                         directory (OUTPUT/checkpoints/step-NNNNNNNNN) or an
                         output directory (its latest complete checkpoint);
                         same as --set "Checkpoint/Resume from=DIR". Without
                         a case file the case is the checkpoint's used.prm
                         (the case and every --set of the run that wrote it)
                         and the output goes on in that checkpoint's output
                         directory: "veisph --resume OUTPUT" alone continues
                         a run; further --set change entries as usual.

A run writes into the output directory (subsection Output, entry Directory):
original.prm, used.prm, statistics.csv, errors.csv (cases with a reference
solution), solution.pvd with solution-NNNNN.pvtu/.vtu, timing.csv,
run_summary.csv and, with checkpointing on (subsection Checkpoint),
checkpoints/step-NNNNNNNNN.

Exit codes: 0 success; 1 invalid input (nothing was run); 3 the run failed
(blow-up, loss of positive definiteness, PPE non-convergence, lost particles,
failed verification): the last good state was written as output and as a
checkpoint; 2 any other error (all ranks are ended).
)";
} // namespace



namespace
{
  /** What the command line asks for. */
  struct CommandLine
  {
    bool help             = false;
    bool print_parameters = false;
    /** --print-parameters=markdown: the manual as Markdown (doc/parameters.md). */
    bool                     markdown = false;
    std::string              file;
    std::vector<std::string> overrides;
    /** The argument of --resume (empty: none). */
    std::string resume;
  };

  /**
   * "--resume DIR" without a case file: the case becomes the used.prm that
   * the checkpoint holds, and the output directory that checkpoint's own
   * (OUTPUT of OUTPUT/checkpoints/step-N) unless a --set chooses one.
   */
  void
  resume_without_case_file(CommandLine &line)
  {
    namespace fs                 = std::filesystem;
    const std::string checkpoint = veisph::checkpoint::resolve(line.resume);
    const fs::path    used       = fs::path(checkpoint) / "used.prm";
    if (!fs::exists(used))
      throw veisph::InputError("Invalid input: --resume without a case file takes the case from the checkpoint's "
                               "used.prm, but <" +
                               checkpoint + "> has none; give the case file: veisph CASE.prm --resume " + line.resume);
    line.file                = used.string();
    fs::path checkpoint_path = fs::absolute(checkpoint).lexically_normal();
    if (checkpoint_path.filename().empty())
      checkpoint_path = checkpoint_path.parent_path();
    const fs::path checkpoints_dir = checkpoint_path.parent_path();
    bool           directory_set   = false;
    for (const auto &o : line.overrides)
      directory_set = directory_set || o.rfind("Output/Directory=", 0) == 0;
    if (!directory_set && checkpoints_dir.filename() == "checkpoints")
      line.overrides.insert(line.overrides.begin(), "Output/Directory=" + checkpoints_dir.parent_path().string());
  }



  CommandLine
  parse_command_line(int argc, char **argv)
  {
    using namespace dealii;
    CommandLine line;
    for (int a = 1; a < argc; ++a)
      {
        const std::string arg = argv[a];
        if (arg == "--help" || arg == "-h")
          line.help = true;
        else if (arg == "--print-parameters")
          line.print_parameters = true;
        else if (arg == "--print-parameters=markdown")
          {
            line.print_parameters = true;
            line.markdown         = true;
          }
        else if (arg == "--set")
          {
            AssertThrow(a + 1 < argc, ExcMessage("Invalid input: --set needs an argument \"Subsection/Entry=value\""));
            line.overrides.push_back(argv[++a]);
          }
        else if (arg.rfind("--set=", 0) == 0)
          line.overrides.push_back(arg.substr(6));
        else if (arg == "--resume")
          {
            AssertThrow(a + 1 < argc, ExcMessage("Invalid input: --resume needs a checkpoint or output directory"));
            line.resume = argv[++a];
            line.overrides.push_back("Checkpoint/Resume from=" + line.resume);
          }
        else if (arg.rfind("--", 0) == 0)
          {
            AssertThrow(false, ExcMessage("Invalid input: unknown option <" + arg + ">; see --help"));
          }
        else
          {
            AssertThrow(line.file.empty(), ExcMessage("Invalid input: more than one case file given (<" + line.file +
                                                      "> and <" + arg + ">)"));
            line.file = arg;
          }
        if (line.help)
          break;
      }
    if (line.file.empty() && !line.resume.empty())
      resume_without_case_file(line);
    return line;
  }



  /**
   * Read the case file of @p line (or the embedded default case) into
   * @p prm and apply the overrides; @p original gets the input as given (with
   * the overrides as comments), @p source its name.
   */
  void
  read_input(const CommandLine &line, const unsigned int rank, dealii::ParameterHandler &prm, std::string &original,
             std::string &source)
  {
    if (line.file.empty())
      {
        source   = "<embedded default case>";
        original = veisph::default_case_prm;
        if (rank == 0)
          std::cout << "No case file given: running the embedded default case (Newtonian Poiseuille start-up, "
                       "dx = 1/20, t = 0.3). See --help."
                    << std::endl;
      }
    else
      {
        source = line.file;
        std::ifstream in(line.file);
        if (!in.good())
          throw veisph::InputError("Invalid input: cannot open the case file <" + line.file + ">");
        std::stringstream text;
        text << in.rdbuf();
        original            = text.str();
        bool sets_something = false;
        for (std::string l; std::getline(text, l);)
          sets_something = sets_something || !dealii::Utilities::trim(l.substr(0, l.find('#'))).empty();
        if (!sets_something)
          throw veisph::InputError("Invalid input: the case file <" + line.file +
                                   "> is empty (it sets no entry). Run veisph without a case file for the embedded "
                                   "default case, or start from a case in prm/ (veisph --print-parameters lists "
                                   "every entry).");
      }
    veisph::read_case(prm, line.file, original, source, line.overrides);
    for (const auto &o : line.overrides)
      original += "\n# command-line override: --set \"" + o + "\"";
    if (!line.overrides.empty())
      original += "\n";
  }
} // namespace



int
main(int argc, char **argv)
{
  using namespace dealii;
  // Open MPI's shared-memory file-pointer component (sharedfp/sm) keeps a
  // named semaphore per file name in /dev/shm while a file is open: a run
  // killed while writing a checkpoint leaves it locked, and every later run
  // then hangs in its first checkpoint. deal.II writes at explicit offsets
  // and needs no shared file pointer: use another component, unless the
  // user chose one.
  setenv("OMPI_MCA_sharedfp", "^sm", 0);
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                   comm = MPI_COMM_WORLD;
  const unsigned int               rank = Utilities::MPI::this_mpi_process(comm);

  std::unique_ptr<veisph::Simulation> simulation;
  // Phase 1: arguments, input and set-up. Every rank does the same work, so
  // an error is raised on all ranks alike: report it once and exit cleanly.
  try
    {
      const CommandLine line = parse_command_line(argc, argv);
      if (line.help)
        {
          if (rank == 0)
            std::cout << usage;
          return 0;
        }
      ParameterHandler prm;
      veisph::Parameters::declare(prm);
      if (line.print_parameters)
        {
          if (rank == 0)
            veisph::print_manual(prm, std::cout,
                                 line.markdown ? veisph::ManualFormat::markdown : veisph::ManualFormat::prm);
          return 0;
        }
      std::string original, source;
      read_input(line, rank, prm, original, source);
      veisph::Parameters parameters;
      parameters.parse(prm, source);
      std::ostringstream used;
      prm.print_parameters(used, ParameterHandler::ShortPRM);
      simulation = std::make_unique<veisph::Simulation>(comm, parameters, original, used.str());
    }
  catch (const std::exception &e)
    {
      if (rank == 0)
        std::cerr << "\nveisph: error\n" << veisph::plain_message(e) << std::endl;
      return 1;
    }

  // Phase 2: the run. An error may arise on one rank only: report it from
  // that rank and end all ranks.
  try
    {
      simulation->run();
    }
  catch (const veisph::RunFailure &e)
    {
      // raised on every rank alike: no rank is left waiting
      if (rank == 0)
        std::cerr << "\nveisph: run failed\n" << e.what() << std::endl;
      return 3;
    }
  catch (const std::exception &e)
    {
      if (rank != 0)
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
      std::cerr << "\nveisph: error on rank " << rank << "\n" << e.what() << std::endl;
      if (Utilities::MPI::n_mpi_processes(comm) > 1)
        MPI_Abort(comm, 2);
      return 2;
    }
  return 0;
}
