// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/utilities.h>

#include <veisph/core/physics_parameters.h>
#include <veisph/io/analytic.h>
#include <veisph/io/reference_errors.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <memory>

namespace veisph
{
  using namespace dealii;

  ReferenceErrors::ReferenceErrors(const MPI_Comm comm, const OutputParameters &output,
                                   const PhysicsParameters &physics, const Geometry &geometry, const double force_x,
                                   const double viscosity, const double volume)
    : communicator(comm)
    , is_root(Utilities::MPI::this_mpi_process(comm) == 0)
    , solution(output.reference_solution)
    , test_mode(output.test_mode)
    , geometry(geometry)
    , reynolds_number(physics.reynolds_number())
    , weissenberg_number(physics.weissenberg_number())
    , viscosity_ratio(physics.viscosity_ratio)
    , force_x(force_x)
    , viscosity(viscosity)
    , volume(volume)
  {}



  void
  ReferenceErrors::create(const std::string &name)
  {
    if (!is_root || !enabled())
      return;
    file_name = name;
    file.open(name);
    file << "time,velocity_l2_error,velocity_linf_error,kinetic_energy,kinetic_energy_exact\n";
    file.flush();
  }



  void
  ReferenceErrors::append(const std::string &name)
  {
    if (!is_root || !enabled())
      return;
    file_name = name;
    file.open(name, std::ios::app);
  }



  std::uintmax_t
  ReferenceErrors::bytes()
  {
    if (!file.is_open())
      return 0;
    file.flush();
    return std::filesystem::file_size(file_name);
  }



  void
  ReferenceErrors::evaluate(const RealParticles &real, const unsigned int np, const unsigned int velocity_offset,
                            const double time, const ConditionalOStream &pcout)
  {
    double       e2 = 0, a2 = 0, emax = 0, amax = 0, ke = 0, ke_exact = 0;
    const double y0 = geometry.lower()[1];
    const double H  = geometry.upper()[1] - y0;
    // wall speeds along x of the bottom and top walls (plane Couette)
    double ub = 0, ut = 0;
    for (const auto &patch : geometry.get_patches())
      if (patch.type == PatchType::wall && std::abs(patch.tangent()[1]) < 1e-12)
        {
          const Point2 mid   = patch.a + 0.5 * (patch.b - patch.a);
          const double speed = patch.tangential_velocity(mid, time) * patch.tangent()[0];
          if (std::abs(mid[1] - y0) < 1e-12)
            ub = speed;
          else
            ut = speed;
        }
    // the y-independent part of the Oldroyd-B series, once per output
    std::unique_ptr<analytic::WatersKingModes> waters_king;
    if (solution == ReferenceSolution::waters_king)
      waters_king =
        std::make_unique<analytic::WatersKingModes>(time, H, reynolds_number, weissenberg_number, viscosity_ratio);
    for (unsigned int i = 0; i < real.n_local; ++i)
      {
        const Point2 &x = real.position[i];
        const double *u = &real.properties[std::size_t(i) * np + velocity_offset];
        Vector2       ua;
        if (solution == ReferenceSolution::taylor_green)
          ua = analytic::taylor_green(x, time, viscosity);
        else if (solution == ReferenceSolution::poiseuille)
          ua[0] = analytic::poiseuille(x[1], time, y0, H, force_x, viscosity);
        else if (solution == ReferenceSolution::waters_king)
          ua[0] = waters_king->velocity(x[1], y0, H, force_x);
        else
          ua[0] = solution == ReferenceSolution::plane_couette_steady ?
                    ub + (ut - ub) * (x[1] - y0) / H :
                    analytic::plane_couette(x[1], time, y0, H, ub, ut, viscosity);
        const Vector2 err = Vector2({u[0], u[1]}) - ua;
        e2 += err.norm_square();
        a2 += ua.norm_square();
        emax = std::max(emax, err.norm());
        amax = std::max(amax, ua.norm());
        ke += 0.5 * volume * (u[0] * u[0] + u[1] * u[1]);
        ke_exact += 0.5 * volume * ua.norm_square();
      }
    e2       = Utilities::MPI::sum(e2, communicator);
    a2       = Utilities::MPI::sum(a2, communicator);
    emax     = Utilities::MPI::max(emax, communicator);
    amax     = Utilities::MPI::max(amax, communicator);
    ke       = Utilities::MPI::sum(ke, communicator);
    ke_exact = Utilities::MPI::sum(ke_exact, communicator);
    // relative errors, absolute ones while the analytic field is still zero
    const bool   at_rest = amax <= 1e-10;
    const double l2      = at_rest ? std::sqrt(e2 * volume) : std::sqrt(e2 / a2);
    const double linf    = at_rest ? emax : emax / amax;
    if (time > 0)
      max_linf_error = std::max(max_linf_error, linf);
    if (test_mode && time > 0)
      pcout << "t = " << std::fixed << std::setprecision(4) << time << std::defaultfloat << std::scientific
            << std::setprecision(1) << "  velocity L2 error " << l2 << "  Linf error " << linf << std::defaultfloat
            << std::endl;
    if (is_root)
      {
        file << std::setprecision(10) << time << ',' << std::setprecision(6) << l2 << ',' << linf << ','
             << std::setprecision(10) << ke << ',' << ke_exact << '\n';
        file.flush();
      }
  }
} // namespace veisph
