# SPDX-License-Identifier: LGPL-2.1-or-later
# The repository stands alone: no file refers to material outside it, to a machine's absolute
# paths or to the work sessions that made it.
ADD_TEST(NAME repository/standalone
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_standalone.sh ${CMAKE_SOURCE_DIR})
SET_TESTS_PROPERTIES(repository/standalone PROPERTIES LABELS "repository")
