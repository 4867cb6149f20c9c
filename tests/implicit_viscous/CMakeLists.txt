# SPDX-License-Identifier: LGPL-2.1-or-later
# The implicit viscous step ('Time/Viscous scheme = implicit'), on 1 and 2 ranks:
# - first_order: the Newtonian Poiseuille start-up (prm/poiseuille_newtonian.prm at dx = 1/20)
#   to t = 0.1 at dt = 0.0125, 0.00625, 0.003125, 0.0015625 through the study's driver
#   (benchmarks/implicit_viscous.py --check; doc/benchmarks.md, "Implicit viscous step"). The
#   observed order in dt, from the differences of the centre-line speed at t = 0.1 between
#   successive dt, must lie in [0.8, 1.2] (measured 0.94 and 0.97: backward Euler), and the Linf
#   error against the series at t = 0.1 below 4.8e-2 at every dt (measured 3.98e-2 at the
#   largest dt, 8.7e-3 at the smallest). Under 10 s.
# - second_order: the same with 'Time/Viscous scheme = crank-nicolson': order in [1.7, 2.3]
#   (measured 2.0 twice), Linf error at t = 0.1 below 4.8e-3 (measured 3.3e-3 to 4.03e-3: the
#   spatial error at dx = 1/20, which the time error at the largest dt partly cancels).
# - failure: a viscous solve limited to 2 iterations must stop the run cleanly (exit code 3)
#   with the message naming the solve, the step and the entries to change.
FOREACH(_ranks 1 2)
  ADD_TEST(NAME implicit_viscous/first_order.mpirun=${_ranks}
    COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/benchmarks/implicit_viscous.py
            --binary $<TARGET_FILE:veisph> --ranks ${_ranks} --nx 20 --end-time 0.1
            --dt 0.0125,0.00625,0.003125,0.0015625 --check 0.8,1.2 --error-bound 4.8e-2)
  ADD_TEST(NAME implicit_viscous/second_order.mpirun=${_ranks}
    COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/benchmarks/implicit_viscous.py
            --binary $<TARGET_FILE:veisph> --ranks ${_ranks} --nx 20 --end-time 0.1 --check-scheme crank-nicolson
            --dt 0.0125,0.00625,0.003125,0.0015625 --check 1.7,2.3 --error-bound 4.8e-3)
  ADD_TEST(NAME implicit_viscous/failure.mpirun=${_ranks}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_failure.py $<TARGET_FILE:veisph> ${_ranks}
            ${CMAKE_SOURCE_DIR}/tests/poiseuille_startup_implicit.prm)
  SET_TESTS_PROPERTIES(implicit_viscous/first_order.mpirun=${_ranks} implicit_viscous/second_order.mpirun=${_ranks}
                       implicit_viscous/failure.mpirun=${_ranks}
                       PROPERTIES LABELS "implicit_viscous" TIMEOUT 300)
ENDFOREACH()
