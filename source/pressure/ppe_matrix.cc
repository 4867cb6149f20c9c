// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 the veisph authors

#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>

#include <veisph/pressure/interleaved_row_sums.h>
#include <veisph/pressure/ppe_matrix.h>

#include <Epetra_CrsMatrix.h>
#include <Epetra_Import.h>
#include <Epetra_Vector.h>

#include <algorithm>

namespace veisph
{
  using namespace dealii;

  PpeMatrix::PpeMatrix() = default;



  PpeMatrix::~PpeMatrix() = default;



  bool
  PpeMatrix::fill(const Rows &r, std::vector<double> &rhs_values)
  {
    const NeighbourList    &nl      = r.nl;
    const unsigned int      n_local = nl.n_particles();
    const unsigned int      n_real  = r.rows.size();
    const Epetra_CrsMatrix &A       = matrix.trilinos_matrix();
    int                    *ptr;
    int                    *ind;
    double                 *val;
    A.ExtractCrsDataPointers(ptr, ind, val);
    const Epetra_Map &col_map = A.ColMap();
    column_of_real.resize(n_real);
    for (unsigned int c = 0; c < n_real; ++c)
      column_of_real[c] = col_map.LID(static_cast<int>(r.rows[c]));
    position_of_column.assign(col_map.NumMyElements(), -1);
    std::fill(val, val + ptr[A.NumMyRows()], 0.0);
    for (unsigned int i = 0; i < n_local; ++i)
      {
        const int row = r.rows[i] - r.offset;
        for (int e = ptr[row]; e < ptr[row + 1]; ++e)
          position_of_column[ind[e]] = e;
        const auto unmark = [&]() {
          for (int e = ptr[row]; e < ptr[row + 1]; ++e)
            position_of_column[ind[e]] = -1;
        };
        const int own = column_of_real[i] < 0 ? -1 : position_of_column[column_of_real[i]];
        if (own < 0)
          {
            unmark();
            return false;
          }
        position_of_column[column_of_real[i]] = -(own + 2);
        int        n_used                     = 1;
        const bool fixed                      = r.dirichlet != nullptr && (*r.dirichlet)[i];
        const bool pinned                     = r.ids[i] == r.pinned_id || fixed;
        double     rhs_i                      = r.rhs[i];
        double     diag                       = 0;
        for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
          {
            const unsigned int c = nl.neighbour[k];
            const unsigned int s = r.candidates.source[c];
            const double       L = r.weights(nl, i, k);
            diag -= L;
            rhs_i -= L * r.candidates.pressure_offset[c];
            if ((pinned && s != i) || (r.dirichlet != nullptr && (*r.dirichlet)[s] && s != i))
              continue;
            const int col = column_of_real[s];
            int       p   = col < 0 ? -1 : position_of_column[col];
            if (p == -1)
              {
                unmark();
                return false;
              }
            if (p >= 0)
              {
                position_of_column[col] = -(p + 2);
                ++n_used;
              }
            else
              p = -p - 2;
            val[p] += L;
          }
        val[own] += diag;
        if (fixed)
          val[own] = 1;
        if (pinned)
          {
            if (val[own] == 0)
              val[own] = 1;
            rhs_i = 0;
          }
        rhs_values[i] = rhs_i;
        unmark();
        if (!r.superset_allowed && n_used != ptr[row + 1] - ptr[row])
          return false;
      }
    take_storage();
    return true;
  }



  void
  PpeMatrix::rebuild(const Rows &r, const IndexSet &owned, const MPI_Comm comm, std::vector<double> &rhs_values)
  {
    const NeighbourList &nl = r.nl;
    clear();
    TrilinosWrappers::SparsityPattern sparsity(owned, comm);
    for (unsigned int i = 0; i < nl.n_particles(); ++i)
      {
        sorted_columns.assign(1, r.rows[i]);
        const auto fixed = [&](const unsigned int s) { return r.dirichlet != nullptr && (*r.dirichlet)[s]; };
        if (r.ids[i] != r.pinned_id && !fixed(i))
          for (std::size_t k = nl.start[i]; k < nl.start[i + 1]; ++k)
            {
              const unsigned int s = r.candidates.source[nl.neighbour[k]];
              if (!fixed(s))
                sorted_columns.push_back(r.rows[s]);
            }
        std::sort(sorted_columns.begin(), sorted_columns.end());
        sorted_columns.erase(std::unique(sorted_columns.begin(), sorted_columns.end()), sorted_columns.end());
        sparsity.add_entries(r.rows[i], sorted_columns.begin(), sorted_columns.end(), true);
      }
    sparsity.compress();
    matrix.reinit(sparsity);
    structure         = true;
    const bool filled = fill(r, rhs_values);
    AssertThrow(filled, ExcInternalError());
  }



  void
  PpeMatrix::clear()
  {
    matrix.clear();
    structure = false;
  }



  void
  PpeMatrix::take_storage()
  {
    epetra = &matrix.trilinos_matrix();
    AssertThrow(epetra->StorageOptimized(), ExcMessage("PPE matrix storage is not optimised."));
    epetra->ExtractCrsDataPointers(row_pointer, column, value);
    n_rows = epetra->NumMyRows();
    if (epetra->Importer() != nullptr)
      column_vector = std::make_unique<Epetra_Vector>(epetra->ColMap());
    else
      column_vector.reset();
  }



  void
  PpeMatrix::vmult(TrilinosWrappers::MPI::Vector &dst, const TrilinosWrappers::MPI::Vector &src) const
  {
    const double *x = src.begin();
    if (column_vector)
      {
        const int ierr = column_vector->Import(*src.trilinos_vector()(0), *epetra->Importer(), Insert);
        AssertThrow(ierr == 0, ExcTrilinosError(ierr));
        x = column_vector->Values();
      }
    double       *y = dst.begin();
    const int    *c = column;
    const double *v = value;
    interleaved_row_sums(
      row_pointer, n_rows, [&](const int k) { return v[k] * x[c[k]]; },
      [&](const unsigned int i, const double sum) { y[i] = sum; });
  }
} // namespace veisph
