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
