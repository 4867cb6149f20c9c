# SPDX-License-Identifier: LGPL-2.1-or-later
# A high-Wi run of the plain conformation formulation fails and is reported cleanly (the case and
# why it is not yet a contrast with the log formulation: plain_conformation_fails.prm); run at 1
# and 2 ranks through the bad-input driver.
FOREACH(_ranks 1 2)
  ADD_TEST(NAME stability/plain_conformation_fails.mpirun=${_ranks}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/../bad_input/check_rejected.sh $<TARGET_FILE:veisph> ${_ranks}
            ${CMAKE_CURRENT_SOURCE_DIR}/plain_conformation_fails.prm
            ${CMAKE_CURRENT_SOURCE_DIR}/plain_conformation_fails.expect)
  # about 8 s on an idle machine; the run's own time limit is generous for loaded machines
  SET_TESTS_PROPERTIES(stability/plain_conformation_fails.mpirun=${_ranks} PROPERTIES LABELS "stability" TIMEOUT 600
                       ENVIRONMENT "VEISPH_TEST_TIMEOUT=500")
ENDFOREACH()

# The contrast of issue 4 in the shipped lid-driven cavity (prm/lid_driven_cavity.prm: Oldroyd-B,
# beta = 0.5, Wi = 1, dx = 1/30, conformation diffusivity 1e-3, to t = 20), one rank: the plain
# formulation loses positive definiteness and is reported (measured: t = 13.78), and the log
# formulation reaches a steady state. Bounds of the log run against what was measured
# (doc/benchmarks.md, lid-driven cavity): min eigenvalue of A >= 0.1 (0.186), max tr A <= 100 (70.2),
# max |u| <= 1, the lid's speed (0.867; the plain run reached 358 before it failed), and from
# t = 10 on the kinetic energy in [0.0105, 0.0122] (0.01121-0.01153). About 3.5 and 2.5 minutes
# on an idle core: labelled slow.
ADD_TEST(NAME stability/cavity_plain_fails
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/../bad_input/check_rejected.sh $<TARGET_FILE:veisph> 1
          ${CMAKE_SOURCE_DIR}/prm/lid_driven_cavity.prm ${CMAKE_CURRENT_SOURCE_DIR}/plain_conformation_fails.expect
          --set "Physics/Conformation formulation=plain" --set "Output/Write particles=false")
ADD_TEST(NAME stability/cavity_log_bounded
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_bounded.sh $<TARGET_FILE:veisph> 1
          ${CMAKE_SOURCE_DIR}/prm/lid_driven_cavity.prm 20 0.1 100 1 10 0.0105 0.0122
          --set "Output/Write particles=false")
SET_TESTS_PROPERTIES(stability/cavity_plain_fails stability/cavity_log_bounded PROPERTIES
                     LABELS "stability;slow" TIMEOUT 1500 ENVIRONMENT "VEISPH_TEST_TIMEOUT=1400")

# Where the first-order time step fails: tests/taylor_green_verlet.prm (dx = 1/25, CFL 0.2, to
# t = 0.1, bound 7e-3 on the max Linf error; the Verlet scheme measured 5.3e-3) run with
# 'Time/Scheme = euler' exceeds the bound (measured 1.1e-2) and must be reported as a failed
# verification. About 1 s; 1 and 2 ranks.
FOREACH(_ranks 1 2)
  ADD_TEST(NAME stability/taylor_green_euler_time_error.mpirun=${_ranks}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/../bad_input/check_rejected.sh $<TARGET_FILE:veisph> ${_ranks}
            ${CMAKE_CURRENT_SOURCE_DIR}/../taylor_green_verlet.prm
            ${CMAKE_CURRENT_SOURCE_DIR}/taylor_green_euler_time_error.expect
            --set "Time/Scheme=euler")
  SET_TESTS_PROPERTIES(stability/taylor_green_euler_time_error.mpirun=${_ranks} PROPERTIES LABELS "stability" TIMEOUT 120)
ENDFOREACH()
