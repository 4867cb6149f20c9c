// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/base/utilities.h>

#include <veisph/core/physics_parameters.h>
#include <veisph/core/run_failure.h>
#include <veisph/particles/particle_system.h>
#include <veisph/rheology/conformation.h>
#include <veisph/rheology/polymer_stress.h>
#include <veisph/sph/operators.h>

#include <cmath>
#include <limits>
#include <sstream>

namespace veisph
{
  using namespace dealii;

  PolymerStress::PolymerStress(const MPI_Comm comm, const RheologyParameters &rheology,
                               const PhysicsParameters &physics, const bool shifting, const double morris_regulariser,
                               const double h)
    : communicator(comm)
    , rheology(rheology)
    , viscosity_ratio(physics.viscosity_ratio)
    , reynolds_number(physics.reynolds_number())
    , weissenberg_number(physics.weissenberg_number())
    , shifting(shifting)
    , morris_eta_h2(morris_regulariser * h * h)
    , polymer_coefficient((1 - physics.viscosity_ratio) / (physics.reynolds_number() * physics.weissenberg_number()))
    , extrapolate_stress(rheology.mirror_stress == MirrorStress::extrapolate)
  {}



  void
  PolymerStress::declare_fields(PropertyLayout &scene_layout)
  {
    const SymmetricMatrix2 A0 = rheology.model.rest_state();
    conformation_offset       = scene_layout.add("conformation", 4, false, [A0](const Point2 &, double *a) {
      a[0] = A0[0][0];
      a[1] = A0[0][1];
      a[2] = A0[1][0];
      a[3] = A0[1][1];
    });
    if (extrapolate_stress) // the previous step's gradients of Phi, for the mirrors: internal
      stress_gradient_offset = scene_layout.add("stress_gradient", 8, false, {}, PropertyLayout::Visibility::internal);
    // what users plot, formed from A when the output is written: tau_p = c_p f_S(A)
    // (units of the momentum equation) and N1 = tau_xx - tau_yy
    // (the layout lives as long as this module)
    scene_layout.add_derived("polymer_stress", 4, false, [this](const double *properties, double *tau) {
      const SymmetricMatrix2 t = stress(properties + conformation_offset);
      tau[0]                   = t[0][0];
      tau[1]                   = t[0][1];
      tau[2]                   = t[1][0];
      tau[3]                   = t[1][1];
    });
    scene_layout.add_derived("first_normal_stress_difference", 1, false, [this](const double *properties, double *n1) {
      const SymmetricMatrix2 t = stress(properties + conformation_offset);
      n1[0]                    = t[0][0] - t[1][1];
    });
    layout = &scene_layout;
  }



  void
  PolymerStress::declare_statistics(StatisticsTable &statistics) const
  {
    statistics.add_column("max_trace", 8, [this]() { return trace_max; });
    statistics.add_column("min_eigenvalue", 8, [this]() { return eigenvalue_min; });
  }



  double
  PolymerStress::solvent_viscosity() const
  {
    return (viscosity_ratio + rheology.evss_alpha) / reynolds_number;
  }



  double
  PolymerStress::elastic_wave_speed() const
  {
    return std::sqrt((1 - viscosity_ratio) / (reynolds_number * weissenberg_number));
  }



  SymmetricMatrix2
  PolymerStress::stress(const double *a) const
  {
    return polymer_coefficient * rheology.model.strain_function(conformation_of(a));
  }



  SymmetricMatrix2
  PolymerStress::conformation_of(const double *a)
  {
    SymmetricMatrix2 A;
    A[0][0] = a[0];
    A[0][1] = a[1];
    A[1][1] = a[3];
    return A;
  }



  SymmetricMatrix2
  PolymerStress::conformation_at(const RealParticles &real, const unsigned int i) const
  {
    return conformation_of(&real.properties[std::size_t(i) * layout->n_properties + conformation_offset]);
  }



  void
  PolymerStress::update(const double dt, const unsigned int step, const double time, const CandidateSet &candidates,
                        const NeighbourList &neighbours, const std::vector<Matrix2> &grad_u,
                        const std::vector<Vector2> &delta_r, const ParticleSystem &particles, RealParticles &real)
  {
    const unsigned int n_local = real.n_local;
    stress_real.resize(real.size());
    // ALE shifting correction: the field (Psi = log A, or A itself) carried
    // to the shifted position, f(x + dr) = f + grad f . dr, with grad f of
    // the step's start values over real particles, ghosts and mirror images
    const bool ale = rheology.ale_conformation_correction && shifting;
    // artificial diffusion kappa lap f of the field, explicit (from the step's start values)
    const bool diffuse = rheology.conformation_diffusivity > 0;
    if (ale || diffuse)
      form_field(real, ale, candidates);
    if (diffuse)
      form_diffusion(dt, n_local, candidates, neighbours);
    if (ale)
      form_shifted_field(n_local, candidates, neighbours, delta_r);
    advance_conformation(dt, step, time, ale, diffuse, grad_u, real);
    particles.update_ghosts(stress_real);
    expand_stress(real, candidates);
    if (extrapolate_stress)
      {
        // with the gradients of the four components at the owned particles, for the next step
        operators::tensor_divergence_and_component_gradients(neighbours, stress_cand, polymer_force,
                                                             real.properties.data() + stress_gradient_offset,
                                                             layout->n_properties);
      }
    else
      operators::tensor_divergence(neighbours, stress_cand, polymer_force);
    for (unsigned int i = 0; i < n_local; ++i)
      polymer_force[i] *= polymer_coefficient;
  }



  void
  PolymerStress::form_field(const RealParticles &real, const bool ale, const CandidateSet &candidates)
  {
    // the field f (Psi or A) of the real particles (and, for the ALE
    // correction, its reflected images on all candidates)
    const bool log_form = rheology.formulation == ConformationFormulation::log;
    field_real.resize(real.size());
    for (unsigned int i = 0; i < real.size(); ++i)
      {
        const SymmetricMatrix2 A = conformation_at(real, i);
        const SymmetricMatrix2 f = log_form ? conformation::log(A) : A;
        for (unsigned int r = 0; r < dim; ++r)
          for (unsigned int c = 0; c < dim; ++c)
            field_real[i][r][c] = f[r][c];
      }
    if (ale)
      candidates.expand_tensor_reflected(field_real, field_cand);
  }



  void
  PolymerStress::form_diffusion(const double dt, const unsigned int n_local, const CandidateSet &candidates,
                                const NeighbourList &neighbours)
  {
    // the images copy their source's field: a zero normal gradient at
    // walls. (The reflected images of field_cand would make the
    // diffusion pull the odd components, the wall shear stress, to zero
    // at the wall: Oldroyd-B Poiseuille's mean error 5e-3 -> 0.6 at
    // kappa = 1e-3.)
    field_images.resize(candidates.size());
    for (unsigned int c = 0; c < candidates.size(); ++c)
      field_images[c] = field_real[candidates.source[c]];
    field_diffusion.assign(n_local, SymmetricMatrix2());
    for (unsigned int i = 0; i < n_local; ++i)
      {
        SymmetricMatrix2 sum;
        for (std::size_t k = neighbours.start[i]; k < neighbours.start[i + 1]; ++k)
          {
            // Morris: lap f_i = sum_j 2 V W'(r)/r r^2/(r^2 + eta^2) (f_i - f_j)
            const double r2 = neighbours.offset(i, k).norm_square();
            const double w  = -2.0 * neighbours.dW[k] * r2 / (r2 + morris_eta_h2);
            const auto  &fj = field_images[neighbours.neighbour[k]];
            sum[0][0] += w * (fj[0][0] - field_real[i][0][0]);
            sum[0][1] += w * (fj[0][1] - field_real[i][0][1]);
            sum[1][1] += w * (fj[1][1] - field_real[i][1][1]);
          }
        field_diffusion[i] = rheology.conformation_diffusivity * dt * sum;
      }
  }



  void
  PolymerStress::form_shifted_field(const unsigned int n_local, const CandidateSet &candidates,
                                    const NeighbourList &neighbours, const std::vector<Vector2> &delta_r)
  {
    // field_shifted: the owned particles' f + grad f . dr, the start of their update
    field_shifted.resize(n_local);
    for (unsigned int i = 0; i < n_local; ++i)
      for (unsigned int r = 0; r < dim; ++r)
        for (unsigned int c = r; c < dim; ++c)
          field_shifted[i][r][c] = field_real[i][r][c];
    component_values.resize(candidates.size());
    for (unsigned int q = 0; q < 3; ++q) // xx, xy, yy
      {
        const unsigned int r = q == 2 ? 1 : 0, c = q == 0 ? 0 : 1;
        for (unsigned int k = 0; k < candidates.size(); ++k)
          component_values[k] = field_cand[k][r][c];
        operators::gradient(neighbours, component_values, component_gradient);
        for (unsigned int i = 0; i < n_local; ++i)
          field_shifted[i][r][c] += component_gradient[i] * delta_r[i];
      }
  }



  void
  PolymerStress::advance_conformation(const double dt, const unsigned int step, const double time, const bool ale,
                                      const bool diffuse, const std::vector<Matrix2> &grad_u, RealParticles &real)
  {
    const unsigned int np       = layout->n_properties;
    const double       Wi       = weissenberg_number;
    const double       evss     = rheology.evss_alpha * Wi / (1 - viscosity_ratio);
    const bool         log_form = rheology.formulation == ConformationFormulation::log;
    double             trace = 0, eig_min = std::numeric_limits<double>::max();
    unsigned int       bad_id = std::numeric_limits<unsigned int>::max();
    for (unsigned int i = 0; i < real.n_local; ++i)
      {
        double          *a = &real.properties[std::size_t(i) * np + conformation_offset];
        SymmetricMatrix2 A = ale && !log_form ? field_shifted[i] : conformation_at(real, i);
        if (log_form)
          {
            SymmetricMatrix2 Psi = ale ? field_shifted[i] : conformation::log(A);
            conformation::advance_log_conformation(Psi, grad_u[i], rheology.model, Wi, dt);
            if (diffuse)
              Psi += field_diffusion[i];
            A = conformation::exp(Psi);
          }
        else
          {
            conformation::advance_conformation(A, grad_u[i], rheology.model, Wi, dt);
            if (diffuse)
              A += field_diffusion[i];
          }
        const double tr   = dealii::trace(A);
        const double lmin = conformation::min_eigenvalue(A);
        if (!(std::isfinite(tr) && std::isfinite(lmin) && lmin > 0 && tr < 1e12))
          bad_id = std::min(bad_id, real.id[i]);
        trace   = std::max(trace, tr);
        eig_min = std::min(eig_min, lmin);
        a[0]    = A[0][0];
        a[1] = a[2]                = A[0][1];
        a[3]                       = A[1][1];
        const SymmetricMatrix2 tau = rheology.model.strain_function(A);
        Matrix2                phi;
        for (unsigned int r = 0; r < dim; ++r)
          for (unsigned int c = 0; c < dim; ++c)
            phi[r][c] = tau[r][c] - evss * (grad_u[i][r][c] + grad_u[i][c][r]);
        stress_real[i] = phi;
      }
    trace_max      = Utilities::MPI::max(trace, communicator);
    eigenvalue_min = Utilities::MPI::min(eig_min, communicator);
    bad_id         = Utilities::MPI::min(bad_id, communicator);
    if (bad_id != std::numeric_limits<unsigned int>::max())
      {
        std::ostringstream message;
        message << "the conformation tensor lost positive definiteness or blew up ("
                << conformation_formulation_names.name(rheology.formulation) << " formulation) at step " << step + 1
                << ", t = " << time + dt << ": first at particle id " << bad_id << "; min eigenvalue " << eigenvalue_min
                << ", max tr A " << trace_max
                << (log_form ? ". Reduce the time step (subsection Time: 'Elastic coefficient', 'CFL coefficient') "
                               "or add solvent-like stabilisation ('EVSS alpha')." :
                               ". Reduce the time step or use 'Conformation formulation = log'.");
        throw RunFailure(message.str());
      }
  }



  void
  PolymerStress::expand_stress(const RealParticles &real, const CandidateSet &candidates)
  {
    const unsigned int np = layout->n_properties;
    if (extrapolate_stress)
      {
        // mirrors carry the Taylor extension tau_src + grad tau_src . (x_m - x_src)
        // with the source's gradient from the previous step; periodic images
        // copy their source (kind real at the source's own position)
        stress_cand.resize(candidates.size());
        for (unsigned int c = 0; c < candidates.size(); ++c)
          {
            const unsigned int src = candidates.source[c];
            stress_cand[c]         = stress_real[src];
            if (candidates.base_kind[c] == CandidateKind::real)
              continue;
            // position of the mirror relative to its source, without periodic shifts
            const Vector2 offset      = candidates.position[c] - candidates.shift[c] - real.position[src];
            const double *gradient_of = &real.properties[std::size_t(src) * np + stress_gradient_offset];
            for (unsigned int q = 0; q < 4; ++q)
              stress_cand[c][q / 2][q % 2] += gradient_of[2 * q] * offset[0] + gradient_of[2 * q + 1] * offset[1];
          }
      }
    else if (rheology.mirror_stress == MirrorStress::copy)
      {
        stress_cand.resize(candidates.size());
        for (unsigned int c = 0; c < candidates.size(); ++c)
          stress_cand[c] = stress_real[candidates.source[c]];
      }
    else
      candidates.expand_stress(stress_real, stress_cand);
  }
} // namespace veisph
