# SPDX-License-Identifier: LGPL-2.1-or-later
SET(TEST_LIBRARIES veisph-core)
SET(TEST_TARGET veisph)
SET(TEST_TIME_LIMIT 600)
# Open MPI refuses to run as root (CI runs as root) and on more ranks than cores without these
SET(DEAL_II_MPIEXEC_PREFLAGS "--allow-run-as-root;--oversubscribe")
DEAL_II_PICKUP_TESTS()
ADD_SUBDIRECTORY(bad_input)
ADD_SUBDIRECTORY(output_files)
ADD_SUBDIRECTORY(stability)
ADD_SUBDIRECTORY(checkpoint)
ADD_SUBDIRECTORY(parallel)
ADD_SUBDIRECTORY(repository)
ADD_SUBDIRECTORY(input)
