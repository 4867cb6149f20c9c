# SPDX-License-Identifier: LGPL-2.1-or-later
#
# Input-validation tests: every NAME.prm in this directory makes one mistake
# (described in its first line) that veisph must reject with a non-zero exit
# code, without hanging, and with an error message containing the fixed
# substring in NAME.expect. Each case runs on 1 and 2 MPI ranks as the ctest
# bad_input/NAME.mpirun=N (label "bad_input"). Two further cases, driven by
# the command line rather than by a file, are registered explicitly:
#   missing_case_file  veisph no-such-case-file.prm  (missing_case_file.expect)
#   unknown_option     veisph --no-such-option       (unknown_option.expect)
# Run them with: ctest -L bad_input (re-run cmake after adding a case).

FILE(GLOB _bad_input_cases ${CMAKE_CURRENT_SOURCE_DIR}/*.prm)
LIST(SORT _bad_input_cases)

SET(_bad_input_driver ${CMAKE_CURRENT_SOURCE_DIR}/check_rejected.sh)

MACRO(VEISPH_ADD_BAD_INPUT_TEST _name _case _expect)
  FOREACH(_n 1 2)
    ADD_TEST(NAME bad_input/${_name}.mpirun=${_n}
             COMMAND bash ${_bad_input_driver} $<TARGET_FILE:veisph> ${_n} ${_case} ${_expect})
    SET_TESTS_PROPERTIES(bad_input/${_name}.mpirun=${_n} PROPERTIES LABELS "bad_input" TIMEOUT 120)
  ENDFOREACH()
ENDMACRO()

FOREACH(_case ${_bad_input_cases})
  GET_FILENAME_COMPONENT(_name ${_case} NAME_WE)
  SET(_expect ${CMAKE_CURRENT_SOURCE_DIR}/${_name}.expect)
  IF(NOT EXISTS ${_expect})
    MESSAGE(FATAL_ERROR "tests/bad_input/${_name}.prm has no ${_name}.expect")
  ENDIF()
  VEISPH_ADD_BAD_INPUT_TEST(${_name} ${_case} ${_expect})
ENDFOREACH()

VEISPH_ADD_BAD_INPUT_TEST(missing_case_file @missing ${CMAKE_CURRENT_SOURCE_DIR}/missing_case_file.expect)
VEISPH_ADD_BAD_INPUT_TEST(unknown_option @option ${CMAKE_CURRENT_SOURCE_DIR}/unknown_option.expect)

# Mistakes in --set arguments, on a shipped case: the message names the argument.
MACRO(VEISPH_ADD_BAD_SET_TEST _name _setting)
  FOREACH(_n 1 2)
    ADD_TEST(NAME bad_input/${_name}.mpirun=${_n}
             COMMAND bash ${_bad_input_driver} $<TARGET_FILE:veisph> ${_n} ${CMAKE_SOURCE_DIR}/prm/poiseuille_newtonian.prm
                     ${CMAKE_CURRENT_SOURCE_DIR}/${_name}.expect --set ${_setting})
    SET_TESTS_PROPERTIES(bad_input/${_name}.mpirun=${_n} PROPERTIES LABELS "bad_input" TIMEOUT 120)
  ENDFOREACH()
ENDMACRO()
VEISPH_ADD_BAD_SET_TEST(set_misspelt_entry "Physics/Viscosity ration=0.2")
VEISPH_ADD_BAD_SET_TEST(set_out_of_range "Pressure solver/Tolerance=2")
