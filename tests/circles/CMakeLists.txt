# SPDX-License-Identifier: LGPL-2.1-or-later
# Circles: the Taylor-Couette profile and the torques of both circles against the analytic solution
# (check_taylor_couette.py on prm/taylor_couette.prm at dx = 1/20).
FOREACH(_n 1 2)
  ADD_TEST(NAME circles/taylor_couette.mpirun=${_n}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_taylor_couette.py $<TARGET_FILE:veisph> ${_n}
            ${CMAKE_SOURCE_DIR}/prm/taylor_couette.prm)
  SET_TESTS_PROPERTIES(circles/taylor_couette.mpirun=${_n} PROPERTIES LABELS "circles" TIMEOUT 300)
ENDFOREACH()
