# SPDX-License-Identifier: LGPL-2.1-or-later
# Checkpoint/restart and clean failure (issue 6), driven by check_checkpoint.sh:
#   restart      SIGKILL mid-run, resume, bit-identical to an uninterrupted run (Oldroyd-B, Newtonian,
#                extrapolated initial guess, velocity-Verlet and Euler steps, flow-rate control,
#                the implicit viscous step)
#   other_ranks  a checkpoint resumed on a different number of ranks agrees to the solver tolerance
#   failure      a failing run stops cleanly with a final output and a checkpoint of its last good state
#                (Oldroyd-B channel; Taylor-Green, whose particles change rank in the failing step)
#   injected_loss  particles deleted in a step (VEISPH_INJECT_FAULT) without a trace: clean stop, exit code 3,
#                a checkpoint of the step before that is bit for bit and resumes
#   repeat       the same case twice on the same ranks: identical (determinism)
#   bad_resume   resuming from a missing or mismatching checkpoint is rejected before the run
SET(_driver ${CMAKE_CURRENT_SOURCE_DIR}/check_checkpoint.sh)
SET(_oldroyd ${CMAKE_CURRENT_SOURCE_DIR}/../poiseuille_oldroyd_b.prm)
SET(_newtonian ${CMAKE_CURRENT_SOURCE_DIR}/../poiseuille_startup.prm)
FOREACH(_n 1 2)
  ADD_TEST(NAME checkpoint/restart_oldroyd_b.mpirun=${_n} COMMAND bash ${_driver} restart $<TARGET_FILE:veisph> ${_n} ${_oldroyd})
  ADD_TEST(NAME checkpoint/restart_newtonian.mpirun=${_n} COMMAND bash ${_driver} restart $<TARGET_FILE:veisph> ${_n} ${_newtonian})
  ADD_TEST(NAME checkpoint/restart_extrapolated_guess.mpirun=${_n} COMMAND bash ${_driver} restart $<TARGET_FILE:veisph> ${_n}
           ${CMAKE_CURRENT_SOURCE_DIR}/poiseuille_extrapolated_guess.prm)
  ADD_TEST(NAME checkpoint/restart_euler.mpirun=${_n} COMMAND bash ${_driver} restart $<TARGET_FILE:veisph> ${_n}
           ${CMAKE_CURRENT_SOURCE_DIR}/poiseuille_euler.prm)
  ADD_TEST(NAME checkpoint/restart_implicit_viscous.mpirun=${_n} COMMAND bash ${_driver} restart $<TARGET_FILE:veisph>
           ${_n} ${CMAKE_CURRENT_SOURCE_DIR}/../poiseuille_oldroyd_b_implicit.prm)
  ADD_TEST(NAME checkpoint/restart_verlet.mpirun=${_n} COMMAND bash ${_driver} restart $<TARGET_FILE:veisph> ${_n}
           ${CMAKE_CURRENT_SOURCE_DIR}/taylor_green_verlet.prm)
  ADD_TEST(NAME checkpoint/restart_flow_rate.mpirun=${_n} COMMAND bash ${_driver} restart $<TARGET_FILE:veisph> ${_n}
           ${CMAKE_CURRENT_SOURCE_DIR}/poiseuille_flow_rate.prm)
  ADD_TEST(NAME checkpoint/other_ranks.mpirun=${_n} COMMAND bash ${_driver} other_ranks $<TARGET_FILE:veisph> ${_n} ${_oldroyd})
  ADD_TEST(NAME checkpoint/failure.mpirun=${_n} COMMAND bash ${_driver} failure $<TARGET_FILE:veisph> ${_n} ${_oldroyd})
  ADD_TEST(NAME checkpoint/failure_taylor_green.mpirun=${_n} COMMAND bash ${_driver} failure $<TARGET_FILE:veisph> ${_n}
           ${CMAKE_CURRENT_SOURCE_DIR}/taylor_green_failure.prm)
  ADD_TEST(NAME checkpoint/injected_loss.mpirun=${_n} COMMAND bash ${_driver} injected_loss $<TARGET_FILE:veisph> ${_n}
           ${CMAKE_CURRENT_SOURCE_DIR}/taylor_green_failure.prm)
  ADD_TEST(NAME checkpoint/repeat.mpirun=${_n} COMMAND bash ${_driver} repeat $<TARGET_FILE:veisph> ${_n} ${_oldroyd})
  ADD_TEST(NAME checkpoint/bad_resume.mpirun=${_n} COMMAND bash ${_driver} bad_resume $<TARGET_FILE:veisph> ${_n} ${_oldroyd})
ENDFOREACH()
SET_TESTS_PROPERTIES(
  checkpoint/restart_oldroyd_b.mpirun=1 checkpoint/restart_oldroyd_b.mpirun=2
  checkpoint/restart_newtonian.mpirun=1 checkpoint/restart_newtonian.mpirun=2
  checkpoint/restart_extrapolated_guess.mpirun=1 checkpoint/restart_extrapolated_guess.mpirun=2
  checkpoint/restart_verlet.mpirun=1 checkpoint/restart_verlet.mpirun=2
  checkpoint/restart_flow_rate.mpirun=1 checkpoint/restart_flow_rate.mpirun=2
  checkpoint/restart_implicit_viscous.mpirun=1 checkpoint/restart_implicit_viscous.mpirun=2
  checkpoint/restart_euler.mpirun=1 checkpoint/restart_euler.mpirun=2
  checkpoint/other_ranks.mpirun=1 checkpoint/other_ranks.mpirun=2
  checkpoint/failure.mpirun=1 checkpoint/failure.mpirun=2
  checkpoint/failure_taylor_green.mpirun=1 checkpoint/failure_taylor_green.mpirun=2
  checkpoint/bad_resume.mpirun=1 checkpoint/bad_resume.mpirun=2
  checkpoint/repeat.mpirun=1 checkpoint/repeat.mpirun=2
  checkpoint/injected_loss.mpirun=1 checkpoint/injected_loss.mpirun=2
  PROPERTIES LABELS "checkpoint" TIMEOUT 600)
