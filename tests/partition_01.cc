// SPDX-License-Identifier: LGPL-2.1-or-later
// Checks that the result does not depend on the MPI partition: the same
// Taylor-Green case (doubly periodic) and Poiseuille channel (walls, periodic
// x) are run for 50 steps on all ranks and on rank 0 alone, with the pressure
// solved to 1e-12; the velocities of every particle (matched by id) must
// agree to max |du| / max |u| <= 1e-8. The default velocity-Verlet steps,
// whose particles carry the previous step's pressure gradient across ranks
// (measured: 5.8e-11 and 1.8e-16), the Taylor-Green case once more with
// the PPE operator's weights in single precision (measured: 7.1e-11), and with
// Euler steps (measured: 1.1e-10 with the AVX2 PPE product, 2e-12 with the
// scalar one).

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <veisph/simulation/parameters.h>
#include <veisph/simulation/simulation.h>

#include <cmath>
#include <iostream>
#include <map>

using namespace dealii;

namespace
{
  std::map<unsigned int, veisph::Vector2>
  run(const MPI_Comm comm, const std::string &prm_text, const std::string &dir)
  {
    ParameterHandler prm;
    veisph::Parameters::declare(prm);
    prm.parse_input_from_string(prm_text);
    prm.enter_subsection("Output");
    prm.set("Directory", dir);
    prm.leave_subsection();
    veisph::Parameters parameters;
    parameters.parse(prm, "partition_01");
    veisph::Simulation simulation(comm, parameters, prm_text, "");
    simulation.run();
    std::vector<unsigned int>    ids;
    std::vector<veisph::Point2>  x;
    std::vector<veisph::Vector2> u;
    simulation.get_state(ids, x, u);
    // collect on rank 0 of comm
    const auto                              all_ids = Utilities::MPI::gather(comm, ids, 0);
    const auto                              all_u   = Utilities::MPI::gather(comm, u, 0);
    std::map<unsigned int, veisph::Vector2> result;
    for (unsigned int r = 0; r < all_ids.size(); ++r)
      for (unsigned int k = 0; k < all_ids[r].size(); ++k)
        result[all_ids[r][k]] = all_u[r][k];
    return result;
  }

  const char *common = R"(
subsection Time
  set Maximum steps = 50
end
subsection Pressure solver
  set Tolerance = 1e-12
end
subsection Output
  set Write particles = false
  set Test mode = true
end
)";
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const unsigned int               rank = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  // silence the runs' own screen output on every rank
  std::streambuf    *cout_buffer = std::cout.rdbuf();
  std::ostringstream sink;

  const std::string taylor_green = R"(
subsection Discretisation
  set Particle spacing = 0.04
end
subsection Physics
  set Rayleigh number = 10000
end
subsection Initial conditions
  set Velocity = -cos(2*pi*x)*sin(2*pi*y); sin(2*pi*x)*cos(2*pi*y)
end
subsection Geometry
  set Patch types       = periodic, periodic, periodic, periodic
  set Periodic partners = 3, 4, 1, 2
end
)";
  const std::string cases[4][2]  = {{"taylor green", std::string(common) + taylor_green},
                                    {"taylor green, single-precision PPE operator",
                                     std::string(common) + taylor_green + R"(
subsection Pressure solver
  set Operator precision = single
end
)"},
                                    {"taylor green, Euler steps", std::string(common) + taylor_green + R"(
subsection Time
  set Scheme = euler
end
)"},
                                    {"poiseuille", std::string(common) + R"(
subsection Discretisation
  set Particle spacing = 0.05
end
subsection Physics
  set Body force = 8; 0
end
)"}};

  for (const auto &c : cases)
    {
      std::cout.rdbuf(sink.rdbuf());
      const auto parallel = run(MPI_COMM_WORLD, c[1], "veisph-partition-all");
      MPI_Comm   single;
      MPI_Comm_split(MPI_COMM_WORLD, rank == 0 ? 0 : MPI_UNDEFINED, 0, &single);
      std::map<unsigned int, veisph::Vector2> serial;
      if (rank == 0)
        {
          serial = run(single, c[1], "veisph-partition-one");
          MPI_Comm_free(&single);
        }
      std::cout.rdbuf(cout_buffer);
      if (rank == 0)
        {
          double       max_diff = 0, max_u = 0;
          unsigned int missing = 0;
          for (const auto &entry : serial)
            {
              const auto it = parallel.find(entry.first);
              if (it == parallel.end())
                {
                  ++missing;
                  continue;
                }
              max_diff = std::max(max_diff, (it->second - entry.second).norm());
              max_u    = std::max(max_u, entry.second.norm());
            }
          const double rel = max_diff / max_u;
          std::cout << c[0] << ": particles " << serial.size() << " / " << parallel.size() << ", missing " << missing
                    << ", max |du|/max|u| " << (rel <= 1e-8 ? "<= 1e-8" : "> 1e-8 FAILED") << std::endl;
        }
    }
  return 0;
}
