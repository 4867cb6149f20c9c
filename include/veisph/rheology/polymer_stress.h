// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_rheology_polymer_stress_h
#define veisph_rheology_polymer_stress_h

#include <deal.II/base/mpi.h>

#include <veisph/boundary/candidates.h>
#include <veisph/core/real_particles.h>
#include <veisph/core/types.h>
#include <veisph/io/statistics_table.h>
#include <veisph/particles/property_layout.h>
#include <veisph/rheology/constitutive_model.h>
#include <veisph/rheology/rheology_parameters.h>
#include <veisph/sph/neighbour_list.h>

#include <vector>

namespace veisph
{
  class ParticleSystem;
  struct PhysicsParameters;

  /**
   * The polymer part of a viscoelastic scene: the conformation tensor of
   * every particle, its update, and the polymer force of the momentum
   * equation. Per step (update()):
   *
   * 1. with the ALE conformation correction or a conformation diffusivity:
   *    the field f (Psi = log A, or A) of the real particles, its images on
   *    every candidate, the explicit diffusion dt kappa lap f and the field
   *    carried to the shifted position f + grad f . dr;
   * 2. the conformation A^n -> A^{n+1} of every owned particle (log or plain
   *    formulation, conformation.h); a run stops (RunFailure, on every rank)
   *    if A loses positive definiteness or tr A blows up;
   * 3. the polymer stress tau_p = f_S(A) with the EVSS split
   *    Phi = tau_p - alpha Wi/(1 - beta) (grad u + grad u^T), its ghosts and
   *    its mirrors (extrapolated with the source's previous-step gradient,
   *    copied or reflected: 'Physics/Mirror stress');
   * 4. the polymer force c_p <div Phi>, c_p = (1 - beta)/(Re Wi), and, for
   *    extrapolated mirrors, the gradients of Phi for the next step.
   *
   * The class owns the scratch arrays of these steps.
   */
  class PolymerStress
  {
  public:
    /**
     * @param shifting whether particles are shifted (the ALE conformation
     *   correction needs it)
     * @param morris_regulariser and @p h: the Morris weights of the diffusion
     */
    PolymerStress(const MPI_Comm comm, const RheologyParameters &rheology, const PhysicsParameters &physics,
                  const bool shifting, const double morris_regulariser, const double h);

    /**
     * Declare the fields of a viscoelastic scene: the conformation (four
     * components, the model's rest state) and, with extrapolated mirror
     * stress, the gradients of the four stress components (eight, internal:
     * not in the particle output unless 'Output/Internal fields'). Also the
     * derived output fields polymer_stress, tau_p = (1 - beta)/(Re Wi)
     * f_S(A) in the units of the momentum equation (a 2x2 tensor), and
     * first_normal_stress_difference, N1 = tau_xx - tau_yy, formed from A
     * when the output is written.
     */
    void
    declare_fields(PropertyLayout &layout);

    /** Declare the columns of statistics.csv that it fills: max_trace and min_eigenvalue of A. */
    void
    declare_statistics(StatisticsTable &statistics) const;

    /** The predictor's viscosity (beta + alpha_evss)/Re. */
    double
    solvent_viscosity() const;

    /** The elastic shear-wave speed c_e = sqrt((1 - beta)/(Re Wi)) of the time-step limit. */
    double
    elastic_wave_speed() const;

    /** Update the conformation and form the polymer force of step @p step + 1 (see the class documentation). */
    void
    update(const double dt, const unsigned int step, const double time, const CandidateSet &candidates,
           const NeighbourList &neighbours, const std::vector<Matrix2> &grad_u, const std::vector<Vector2> &delta_r,
           const ParticleSystem &particles, RealParticles &real);

    /** c_p <div Phi> of every owned particle, from the last update(). */
    const std::vector<Vector2> &
    force() const
    {
      return polymer_force;
    }

    /** The largest tr A of the last update (all ranks). */
    double
    max_trace() const
    {
      return trace_max;
    }

    /** The smallest eigenvalue of A of the last update (all ranks). */
    double
    min_eigenvalue() const
    {
      return eigenvalue_min;
    }

    /** Offset of the conformation A (xx, xy, yx, yy) in a particle's properties. */
    unsigned int
    conformation_field() const
    {
      return conformation_offset;
    }

    /**
     * The polymer stress tau_p = (1 - beta)/(Re Wi) f_S(A) of the
     * conformation @p a (xx, xy, yx, yy), in the units of the momentum
     * equation (rho U^2).
     */
    SymmetricMatrix2
    stress(const double *a) const;

  private:
    /** The field f (Psi or A) of the real particles and, for the ALE correction, its reflected images. */
    void
    form_field(const RealParticles &real, const bool ale, const CandidateSet &candidates);

    /** dt kappa lap f of every owned particle (Morris weights, images copying their source). */
    void
    form_diffusion(const double dt, const unsigned int n_local, const CandidateSet &candidates,
                   const NeighbourList &neighbours);

    /** f + grad f . dr of every owned particle: the start of its update. */
    void
    form_shifted_field(const unsigned int n_local, const CandidateSet &candidates, const NeighbourList &neighbours,
                       const std::vector<Vector2> &delta_r);

    /** A^n -> A^{n+1} and Phi of every owned particle; RunFailure (collective) if A fails. */
    void
    advance_conformation(const double dt, const unsigned int step, const double time, const bool ale,
                         const bool diffuse, const std::vector<Matrix2> &grad_u, RealParticles &real);

    /** Phi of every candidate ('Physics/Mirror stress'). */
    void
    expand_stress(const RealParticles &real, const CandidateSet &candidates);

    /** A from its four stored components @p a (xx, xy, yx, yy). */
    static SymmetricMatrix2
    conformation_of(const double *a);

    /** A of real particle @p i, from its properties. */
    SymmetricMatrix2
    conformation_at(const RealParticles &real, const unsigned int i) const;

    MPI_Comm           communicator;
    RheologyParameters rheology;
    double             viscosity_ratio;
    double             reynolds_number;
    double             weissenberg_number;
    bool               shifting;
    double             morris_eta_h2;
    /** c_p = (1 - beta)/(Re Wi). */
    double polymer_coefficient;

    /** The scene's fields (declare_fields()); its n_properties is read at each update. */
    const PropertyLayout *layout              = nullptr;
    unsigned int          conformation_offset = 0;
    /** Whether mirrors extrapolate the stress (the particles then store its gradients). */
    bool         extrapolate_stress     = false;
    unsigned int stress_gradient_offset = 0;

    double trace_max = 0, eigenvalue_min = 0;

    std::vector<Matrix2>          stress_real, stress_cand;
    std::vector<Vector2>          polymer_force;
    std::vector<double>           component_values;
    std::vector<Vector2>          component_gradient;
    std::vector<Matrix2>          field_real, field_cand;
    std::vector<SymmetricMatrix2> field_shifted;
    /** The field copied to every candidate (the diffusion's images). */
    std::vector<Matrix2> field_images;
    /** dt kappa lap f of every owned particle ('Conformation diffusivity'). */
    std::vector<SymmetricMatrix2> field_diffusion;
  };
} // namespace veisph

#endif
