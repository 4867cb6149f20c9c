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
# beta = 0.5, Wi = 1, dx = 1/30, to t = 20), one rank: the plain formulation fails and is reported
# (measured: t = 18.15 and, after a round-off-level change of the PPE product, t = 14.68), and the
# log formulation runs to t = 20 in a statistically steady state. Bounds of the log run, against
# what two builds measured (doc/benchmarks.md, session 6): min eigenvalue of A >= 0.1 (0.167),
# max tr A <= 300 (197, 204), max |u| <= 2 (1.41; the plain run reached 16 before it failed), and
# from t = 10 on the kinetic energy in [0.0075, 0.0135] (0.0095-0.0110, 0.0092-0.0118). It holds at
# this resolution only: at dx = 1/20 the log run blows up too (doc/cases.md). About 3.5 minutes
# each on an idle core: labelled slow.
ADD_TEST(NAME stability/cavity_plain_fails
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/../bad_input/check_rejected.sh $<TARGET_FILE:veisph> 1
          ${CMAKE_SOURCE_DIR}/prm/lid_driven_cavity.prm ${CMAKE_CURRENT_SOURCE_DIR}/plain_conformation_fails.expect
          --set "Physics/Conformation formulation=plain" --set "Output/Write particles=false")
ADD_TEST(NAME stability/cavity_log_bounded
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_bounded.sh $<TARGET_FILE:veisph> 1
          ${CMAKE_SOURCE_DIR}/prm/lid_driven_cavity.prm 20 0.1 300 2 10 0.0075 0.0135
          --set "Output/Write particles=false")
SET_TESTS_PROPERTIES(stability/cavity_plain_fails stability/cavity_log_bounded PROPERTIES
                     LABELS "stability;slow" TIMEOUT 1500 ENVIRONMENT "VEISPH_TEST_TIMEOUT=1400")
