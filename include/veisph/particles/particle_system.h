// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_particles_particle_system_h
#define veisph_particles_particle_system_h

#include <deal.II/base/mpi.h>

#include <veisph/boundary/geometry.h>
#include <veisph/core/real_particles.h>
#include <veisph/core/types.h>
#include <veisph/particles/particle_snapshot.h>
#include <veisph/particles/property_layout.h>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace veisph
{
  /**
   * Owner of the particles: the background p::d::Triangulation (with p4est
   * periodicity on periodic box sides), the Particles::ParticleHandler (MPI
   * ownership, migration, output) and the halo exchange of ghost particles
   * over the ghost-cell layer (including periodic ghost cells, which deal.II
   * 9.4's own ghost-particle exchange misses).
   *
   * Invariant: no flat index survives sort(); gather() must follow it.
   */
  class ParticleSystem
  {
  public:
    /**
     * Build the background mesh for @p geometry: cells of width m dx >=
     * @p support (m = @p cell_width_factor, 0: automatic), one padding cell
     * beyond non-periodic sides, faces at whole multiples of dx from the
     * lower corner so that no lattice particle lies on a face.
     */
    ParticleSystem(const MPI_Comm comm, const Geometry &geometry, const double spacing, const double support,
                   const unsigned int cell_width_factor, const PropertyLayout &layout, const std::string &source);
    ~ParticleSystem();

    /**
     * Fill the fluid region with a lattice x = lower + (i + 1/2, j + 1/2) dx,
     * keeping the points where @p is_fluid holds, with the initial values of
     * the layout's fields (PropertyLayout::initialise()). Particle ids are
     * the lattice indices, independent of the partition. Returns the number
     * of lattice points on all ranks where @p in_domain holds but
     * @p is_fluid does not (0 without @p in_domain; evaluated only where
     * @p is_fluid fails). Collective.
     */
    std::size_t
    create_lattice(const std::function<bool(const Point2 &)> &is_fluid,
                   const std::function<bool(const Point2 &)> &in_domain = {});

    /** Number of particles over all ranks. */
    unsigned int
    n_global_particles() const;

    /** Number of particles owned by this rank. */
    unsigned int
    n_locally_owned_particles() const;

    /**
     * Re-bin after the positions changed: wrap periodic coordinates, sort into
     * cells and ranks. Throws if a particle was lost.
     */
    void
    sort();

    /**
     * Owned particles of the most loaded rank divided by the mean over the
     * ranks (1: balanced). Collective.
     */
    double
    load_imbalance() const;

    /**
     * Repartition the background mesh so that the ranks carry about equal
     * weight, a cell weighing 1 + 16 x (particles in it); the particles move
     * with their cells. The weights are saved with a checkpoint, and load()
     * repartitions with them, so that a resumed run has the partition it
     * was saved with. Collective; call gather() afterwards.
     */
    void
    rebalance();

    /** Gather owned particles, number them, and exchange ghosts. */
    void
    gather(RealParticles &particles);

    /**
     * Refresh the ghost part of a per-real-particle field with
     * @p n_components doubles per particle (the owned part is sent).
     */
    void
    update_ghosts(std::vector<double> &values, const unsigned int n_components) const
    {
      update_ghosts(values.data(), n_components);
    }

    /**
     * As above, for @p values of n_components doubles per real particle
     * held elsewhere (e.g. an array of Vector2 or Matrix2, whose components
     * are contiguous).
     */
    void
    update_ghosts(double *values, const unsigned int n_components) const;

    /** As above, for a vector per real particle, exchanged in place. */
    void
    update_ghosts(std::vector<Vector2> &values) const
    {
      static_assert(sizeof(Vector2) == dim * sizeof(double), "a Vector2 must be exactly its components");
      update_ghosts(reinterpret_cast<double *>(values.data()), dim);
    }

    /** As above, for a 2x2 tensor per real particle ([0][0], [0][1], [1][0], [1][1]), exchanged in place. */
    void
    update_ghosts(std::vector<Matrix2> &values) const
    {
      static_assert(sizeof(Matrix2) == dim * dim * sizeof(double), "a Matrix2 must be exactly its components");
      update_ghosts(reinterpret_cast<double *>(values.data()), dim * dim);
    }

    /** Write positions and properties of the owned particles (same order as gather()). */
    void
    scatter(const std::vector<Point2> &positions, const std::vector<double> &properties);

    /**
     * Write solution-NNNNN.R.vtu (this rank's owned particles) and, on rank
     * 0, solution-NNNNN.pvtu; returns the .pvtu file name. The particles are
     * VTK_VERTEX cells with the point data id (Int64) and the layout's
     * output fields (PropertyLayout::output_fields(), the internal ones only
     * with @p internal_fields) in Float64: vectors with three components,
     * 2x2 tensors with nine (3x3 row by row), other fields of several
     * components as scalars NAME_0, NAME_1, ... Collective.
     */
    std::string
    write_output(const std::string &directory, const unsigned int counter, const bool internal_fields) const;

    /**
     * Write the mesh and the particles (positions, ids, properties) to
     * @p file_base and its companion files (deal.II's
     * Triangulation::save(); collective).
     */
    void
    save(const std::string &file_base) const;

    /**
     * Replace the particles by those saved with save() at @p file_base
     * (collective; the number of ranks may differ from the saving run). Call
     * sort() and gather() afterwards.
     */
    void
    load(const std::string &file_base);

    /**
     * Record the owned particles as they are now (cell, id, position,
     * properties) in @p snapshot.
     */
    void
    take_snapshot(ParticleSnapshot &snapshot) const;

    /**
     * Replace the particles by those of @p snapshot (taken on this rank,
     * on the same mesh partition), each in the cell it was in, whatever
     * happened to the particles since: moved, sent to another rank, lost
     * or deleted. Collective; it cannot fail. Call gather() afterwards.
     */
    void
    restore_snapshot(const ParticleSnapshot &snapshot);

    /**
     * Delete the owned particles whose id @p select picks, without the
     * particle_lost signal (as deal.II's sort drops a particle in some
     * cases). For the tests of the failure path only (a fault injected
     * with VEISPH_INJECT_FAULT); the next sort() reports the loss. Collective.
     */
    void
    delete_particles(const std::function<bool(const unsigned int)> &select);

    /**
     * Write solution-NNNNN.h5 with parallel HDF5 (one file for all ranks;
     * ranks without particles take no part) and return its name. The same
     * fields as write_output(), through deal.II's writer in single
     * precision (the id too; the positions in double): vector fields as
     * vectors, all others as scalar components (a tensor as NAME_xx,
     * NAME_xy, NAME_yx, NAME_yy). Collective.
     */
    std::string
    write_hdf5(const std::string &directory, const unsigned int counter, const bool internal_fields) const;

    /**
     * Write the XDMF index @p file of the HDF5 outputs @p records (time,
     * .h5 name), each holding all current particles and the data sets that
     * write_hdf5() writes with the same @p internal_fields. Call on one
     * rank.
     */
    void
    write_xdmf(const std::string &file, const std::vector<std::pair<double, std::string>> &records,
               const bool internal_fields) const;

    /** Halo traffic of this rank, for performance reports. */
    struct GhostStatistics
    {
      /** Ghost particles received by the last gather(). */
      unsigned int n_ghost = 0;
      /** Bytes of particle records sent to other ranks by the last gather(). */
      std::size_t gather_bytes_sent = 0;
      /** Bytes sent by update_ghosts() since the last gather(). */
      std::size_t update_bytes_sent = 0;
    };

    /** This rank's ghost count and halo traffic (see GhostStatistics). */
    GhostStatistics
    ghost_statistics() const;

    /** Particles lost (deal.II particle_lost signal) since construction. */
    unsigned int
    n_lost_particles() const;

    /** Number of background cells in x and y, and the cell widths. */
    std::array<unsigned int, 2>
    n_cells() const;

    /** Width of the background cells in x and y (at least the kernel support). */
    std::array<double, 2>
    cell_width() const;

    const MPI_Comm &
    get_communicator() const;

  private:
    /** deal.II's sort into cells and ranks; returns the number of particles lost in it on all ranks (collective). */
    unsigned int
    sort_into_cells();

    /** Repartition with the stored cell weights. */
    void
    repartition();

    /** Create the ParticleHandler on the current mesh and count lost particles. */
    void
    make_handler();

    struct Implementation;
    std::unique_ptr<Implementation> impl;
  };
} // namespace veisph

#endif
