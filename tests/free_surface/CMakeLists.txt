# SPDX-License-Identifier: LGPL-2.1-or-later
# The hydrostatic column with a free top (prm/hydrostatic.prm) at dx = 1/20 to t = 1, on 1 and 2
# ranks (check_hydrostatic.py): the free surface is detected (the top row, nothing below it), and
# the pressure and the spurious speeds are bounded. Measured on 1 and 2 ranks (doc/cases.md):
# pressure error max |p - (H - y)| / H = 2.500e-2 at t = 1, which is dx/2 (the surface particles,
# half a spacing below H, hold p = 0), and max |u| = 2.4e-10; bounds 2.6e-2 and 1e-6. With the
# Morris pressure Laplacian instead, max |u| is 3e-2 at t = 0.25 and the column blows up at t = 6.
# The Dirichlet rows of the PPE are checked in its three forms: the matrix-free operator (the
# default), the assembled matrix (hydrostatic_matrix; max |u| 4.7e-10) and the assembled matrix
# with ML AMG (hydrostatic_amg; 4.0e-13). A few seconds each.
SET(_case ${CMAKE_SOURCE_DIR}/prm/hydrostatic.prm)
SET(_short --set "Discretisation/Particle spacing=0.05" --set "Time/End time=1" --set "Output/Interval=0.25")
FOREACH(_ranks 1 2)
  ADD_TEST(NAME free_surface/hydrostatic.mpirun=${_ranks}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_hydrostatic.py $<TARGET_FILE:veisph> ${_ranks}
            ${_case} 2.6e-2 1e-6 ${_short})
  ADD_TEST(NAME free_surface/hydrostatic_matrix.mpirun=${_ranks}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_hydrostatic.py $<TARGET_FILE:veisph> ${_ranks}
            ${_case} 2.6e-2 1e-6 ${_short} --set "Pressure solver/Operator=matrix")
  ADD_TEST(NAME free_surface/hydrostatic_amg.mpirun=${_ranks}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_hydrostatic.py $<TARGET_FILE:veisph> ${_ranks}
            ${_case} 2.6e-2 1e-6 ${_short} --set "Pressure solver/Preconditioner=amg")
  SET_TESTS_PROPERTIES(free_surface/hydrostatic.mpirun=${_ranks} free_surface/hydrostatic_matrix.mpirun=${_ranks}
                       free_surface/hydrostatic_amg.mpirun=${_ranks} PROPERTIES LABELS "free_surface" TIMEOUT 300)
ENDFOREACH()
