# SPDX-License-Identifier: LGPL-2.1-or-later
# Cases of prm/ checked against their analytic solutions through the main binary:
#   kolmogorov  the laminar amplitude of prm/kolmogorov.prm at 32 particles per wavelength
#   flow_rate   a channel driven by 'Flow rate control': its force, mean velocity and profile
FOREACH(_n 1 2)
  ADD_TEST(NAME cases/kolmogorov.mpirun=${_n}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_kolmogorov.py $<TARGET_FILE:veisph> ${_n}
            ${CMAKE_SOURCE_DIR}/prm/kolmogorov.prm ${CMAKE_SOURCE_DIR})
  SET_TESTS_PROPERTIES(cases/kolmogorov.mpirun=${_n} PROPERTIES LABELS "cases" TIMEOUT 300)
ENDFOREACH()
FOREACH(_n 1 2)
  ADD_TEST(NAME cases/flow_rate.mpirun=${_n}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_flow_rate.py $<TARGET_FILE:veisph> ${_n}
            ${CMAKE_CURRENT_SOURCE_DIR}/flow_rate_poiseuille.prm ${CMAKE_SOURCE_DIR})
  SET_TESTS_PROPERTIES(cases/flow_rate.mpirun=${_n} PROPERTIES LABELS "cases" TIMEOUT 300)
ENDFOREACH()
