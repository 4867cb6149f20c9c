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
# The post-processing tools on short 2-rank runs of the Oldroyd-B channel (check_tools.py):
#   plot_runs      scripts/plot_runs.py: PNGs of a run and of synthetic probes.csv/lines.csv, clear errors
#   veisph_output  scripts/veisph_output.py reads the vtu and the hdf5 output alike (also with an empty rank)
#   paraview       ParaView's readers (check_paraview.py under pvbatch) see the same; skipped without pvbatch
FOREACH(_mode plot_runs veisph_output paraview)
  ADD_TEST(NAME output_files/${_mode}.mpirun=2
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_tools.py ${_mode} $<TARGET_FILE:veisph>
            ${CMAKE_SOURCE_DIR}/prm/poiseuille.prm)
  SET_TESTS_PROPERTIES(output_files/${_mode}.mpirun=2 PROPERTIES LABELS "output" TIMEOUT 300)
ENDFOREACH()
SET_TESTS_PROPERTIES(output_files/paraview.mpirun=2 PROPERTIES SKIP_RETURN_CODE 77)
# Probes and sample lines against the analytic channel start-up, continued bit for bit by a resume
# without the case file; the viscoelastic columns (check_probes.py).
FOREACH(_n 1 2)
  ADD_TEST(NAME output_files/probes.mpirun=${_n}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_probes.py $<TARGET_FILE:veisph> ${_n}
            ${CMAKE_SOURCE_DIR}/tests/poiseuille_startup.prm ${CMAKE_SOURCE_DIR})
  SET_TESTS_PROPERTIES(output_files/probes.mpirun=${_n} PROPERTIES LABELS "output" TIMEOUT 300)
ENDFOREACH()
# tau_p and N1 of the particle output against steady Oldroyd-B channel flow (prm/poiseuille.prm at
# dx = 0.05 to t = 10; the measured errors and why the bounds are what they are:
# check_polymer_stress.py). About 13 s on one rank, 15-30 s on two.
FOREACH(_ranks 1 2)
  ADD_TEST(NAME output_files/polymer_stress.mpirun=${_ranks}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_polymer_stress.py $<TARGET_FILE:veisph>
            ${CMAKE_SOURCE_DIR}/prm/poiseuille.prm ${_ranks})
  SET_TESTS_PROPERTIES(output_files/polymer_stress.mpirun=${_ranks} PROPERTIES LABELS "output" TIMEOUT 300)
ENDFOREACH()
