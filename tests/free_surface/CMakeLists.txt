# SPDX-License-Identifier: LGPL-2.1-or-later
# The hydrostatic column with a free top (prm/hydrostatic.prm) at dx = 1/20 to t = 1, on 1 and 2
# ranks (check_hydrostatic.py): the free surface is detected, and the pressure and the spurious
# speeds are bounded. Measured on 1 and 2 ranks alike (doc/cases.md): pressure error
# max |p - (H - y)| / H = 4.1e-3 at t = 1 and max |u| = 3.96e-2 (at t = 0.25; the column expands
# by about 2% in its first time unit, the spurious motion the case shows); bounds 6e-3 and 5e-2.
# A few seconds each.
FOREACH(_ranks 1 2)
  ADD_TEST(NAME free_surface/hydrostatic.mpirun=${_ranks}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_hydrostatic.py $<TARGET_FILE:veisph> ${_ranks}
            ${CMAKE_SOURCE_DIR}/prm/hydrostatic.prm 6e-3 5e-2
            --set "Discretisation/Particle spacing=0.05" --set "Time/End time=1" --set "Output/Interval=0.25")
  SET_TESTS_PROPERTIES(free_surface/hydrostatic.mpirun=${_ranks} PROPERTIES LABELS "free_surface" TIMEOUT 300)
ENDFOREACH()
