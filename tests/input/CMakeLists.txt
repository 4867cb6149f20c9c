# SPDX-License-Identifier: LGPL-2.1-or-later
# Inputs read by the main binary, driven by scripts:
#   dimensionless_groups  Re and Wi given directly run like Ra, Pr and El; used.prm states them all
FOREACH(_n 1 2)
  ADD_TEST(NAME input/dimensionless_groups.mpirun=${_n}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_dimensionless_groups.sh $<TARGET_FILE:veisph> ${_n}
                   ${CMAKE_CURRENT_SOURCE_DIR}/channel.prm)
  SET_TESTS_PROPERTIES(input/dimensionless_groups.mpirun=${_n} PROPERTIES LABELS "input" TIMEOUT 300)
ENDFOREACH()
