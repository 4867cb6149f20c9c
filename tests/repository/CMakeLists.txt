# SPDX-License-Identifier: LGPL-2.1-or-later
# The repository stands alone: no file refers to material outside it, to a machine's absolute
# paths or to the numbered rounds of work that made it.
ADD_TEST(NAME repository/standalone
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_standalone.sh ${CMAKE_SOURCE_DIR})
SET_TESTS_PROPERTIES(repository/standalone PROPERTIES LABELS "repository")
# The parts of the source include each other in one direction only (doc/design.md).
ADD_TEST(NAME repository/layering
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.sh ${CMAKE_SOURCE_DIR})
SET_TESTS_PROPERTIES(repository/layering PROPERTIES LABELS "repository")
# doc/parameters.md is in sync with the declarations, and --print-parameters is a valid case file.
ADD_TEST(NAME repository/parameters_doc
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_parameters_doc.sh $<TARGET_FILE:veisph> ${CMAKE_SOURCE_DIR})
SET_TESTS_PROPERTIES(repository/parameters_doc PROPERTIES LABELS "repository")
