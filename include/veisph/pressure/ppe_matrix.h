// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#ifndef veisph_pressure_ppe_matrix_h
#define veisph_pressure_ppe_matrix_h

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/types.h>

#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <veisph/boundary/candidates.h>
#include <veisph/sph/neighbour_list.h>
#include <veisph/sph/operators.h>

#include <memory>
#include <vector>

class Epetra_CrsMatrix;
class Epetra_Vector;

namespace veisph
{
  /**
   * The assembled pressure Poisson matrix ('Pressure solver/Operator =
   * matrix', and always for AMG) as a TrilinosWrappers::SparseMatrix: row i
   * has -sum_k L_k on the diagonal and L_k in the column of the source
   * particle of neighbour k (mirrors and periodic images fold into their
   * parent's column, the particle's own into the diagonal); a neighbour's
   * known pressure offset moves to the right-hand side. The values go
   * straight from the pair loop into Epetra's CRS storage (no per-entry
   * arrays). The structure is kept from step to step and rebuilt only when
   * a row needs a column it does not hold (or, for AMG, whose aggregation
   * sees the graph, when it holds more than the row needs).
   *
   * Its product vmult() sums each row in Epetra's storage order starting
   * from zero, as Epetra's kernel does, so it is bitwise identical to
   * Epetra_CrsMatrix::Multiply(); four rows are summed at a time
   * (interleaved_row_sums()).
   */
  class PpeMatrix
  {
  public:
    PpeMatrix();
    ~PpeMatrix();

    /** What fill() and rebuild() need of the step. */
    struct Rows
    {
      const NeighbourList               &nl;
      const operators::LaplacianWeights &weights;
      const CandidateSet                &candidates;
      /** The global row of every real particle. */
      const std::vector<unsigned int> &rows;
      const std::vector<unsigned int> &ids;
      /** b_i of every owned particle, without the mirror terms. */
      const std::vector<double> &rhs;
      /** The first owned row. */
      unsigned int offset;
      /** The id of the particle whose row keeps only its diagonal (none: the largest unsigned). */
      unsigned int pinned_id;
      /** Whether the structure may hold entries the rows do not need (not for AMG). */
      bool superset_allowed;
      /**
       * Per real particle, 1 where the pressure is fixed to 0 (nullptr:
       * none): an identity row with a zero right-hand side, its column
       * left out of the other rows.
       */
      const std::vector<char> *dirichlet = nullptr;
    };

    /** Whether a structure exists. */
    bool
    has_structure() const
    {
      return structure;
    }

    /**
     * Write this step's values into the current structure and the
     * right-hand side with the mirror terms into @p rhs_values; the pinned
     * row keeps only its diagonal (1 if that is zero) and a zero right-hand
     * side. Returns false if an entry is missing from the structure, or if
     * it holds more than the rows need where that is not allowed.
     */
    bool
    fill(const Rows &r, std::vector<double> &rhs_values);

    /** A new structure for this step's rows (on the rows @p owned), then fill(). Collective. */
    void
    rebuild(const Rows &r, const dealii::IndexSet &owned, const MPI_Comm comm, std::vector<double> &rhs_values);

    /** Release the matrix. */
    void
    clear();

    /** dst = A src, bitwise as Epetra's product (see the class documentation). */
    void
    vmult(dealii::TrilinosWrappers::MPI::Vector &dst, const dealii::TrilinosWrappers::MPI::Vector &src) const;

    /** The Trilinos matrix (for the preconditioners). */
    const dealii::TrilinosWrappers::SparseMatrix &
    trilinos_matrix() const
    {
      return matrix;
    }

  private:
    /** Take the CRS arrays (and the importer) of the matrix; after every structure change. */
    void
    take_storage();

    dealii::TrilinosWrappers::SparseMatrix matrix;
    bool                                   structure = false;

    // the CRS arrays of the product
    const Epetra_CrsMatrix        *epetra      = nullptr;
    int                           *row_pointer = nullptr;
    int                           *column      = nullptr;
    double                        *value       = nullptr;
    int                            n_rows      = 0;
    std::unique_ptr<Epetra_Vector> column_vector;

    // fill() scratch, kept between steps
    /** Epetra local column of every real particle in the current matrix (-1: none). */
    std::vector<int> column_of_real;
    /**
     * Per local column while its row is filled: -1 (not in the row), p >= 0
     * (at position p, not yet used) or -(p + 2) (at position p, used).
     */
    std::vector<int>                             position_of_column;
    std::vector<dealii::types::global_dof_index> sorted_columns;
  };
} // namespace veisph

#endif
