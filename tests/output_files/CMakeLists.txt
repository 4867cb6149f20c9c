# SPDX-License-Identifier: LGPL-2.1-or-later
# The .pvd/.pvtu/.vtu output opened with VTK's own XML readers (needs python3-vtk9).
ADD_TEST(NAME output_files/vtk_readable.mpirun=2
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_vtk.py $<TARGET_FILE:veisph>
          ${CMAKE_SOURCE_DIR}/prm/poiseuille_newtonian.prm)
SET_TESTS_PROPERTIES(output_files/vtk_readable.mpirun=2 PROPERTIES LABELS "output" TIMEOUT 300)
# HDF5/XDMF output read with h5py (python3-h5py), including a rank without particles.
ADD_TEST(NAME output_files/hdf5_readable.mpirun=2
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_hdf5.py $<TARGET_FILE:veisph>
          ${CMAKE_SOURCE_DIR}/prm/poiseuille.prm)
SET_TESTS_PROPERTIES(output_files/hdf5_readable.mpirun=2 PROPERTIES LABELS "output" TIMEOUT 300)
