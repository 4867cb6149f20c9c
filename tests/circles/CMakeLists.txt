# SPDX-License-Identifier: LGPL-2.1-or-later
# Circles: the Taylor-Couette profile and the torques of both circles against the analytic solution
# (check_taylor_couette.py on prm/taylor_couette.prm at dx = 1/20), and its Oldroyd-B variant's
# velocity, conformation and torques (check_taylor_couette_oldroyd_b.py, beta = 0.5, Wi = 0.25).
FOREACH(_n 1 2)
  ADD_TEST(NAME circles/taylor_couette.mpirun=${_n}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_taylor_couette.py $<TARGET_FILE:veisph> ${_n}
            ${CMAKE_SOURCE_DIR}/prm/taylor_couette.prm)
  SET_TESTS_PROPERTIES(circles/taylor_couette.mpirun=${_n} PROPERTIES LABELS "circles" TIMEOUT 300)
ENDFOREACH()
FOREACH(_n 1 2)
  ADD_TEST(NAME circles/taylor_couette_oldroyd_b.mpirun=${_n}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_taylor_couette_oldroyd_b.py $<TARGET_FILE:veisph> ${_n}
            ${CMAKE_SOURCE_DIR}/prm/taylor_couette.prm ${CMAKE_SOURCE_DIR})
  SET_TESTS_PROPERTIES(circles/taylor_couette_oldroyd_b.mpirun=${_n} PROPERTIES LABELS "circles" TIMEOUT 300)
ENDFOREACH()
