# SPDX-License-Identifier: LGPL-2.1-or-later
# Verification of the temperature equation: transient conduction between two walls at 30
# particles across the gap (conduction.prm, Ra = 100, Pr = 1, to t = 1) against the series
# solution, on 1 and 2 ranks, through the study's driver (benchmarks/temperature_conduction.py;
# doc/benchmarks.md, "Temperature: transient conduction"). Under 2 s each.
# - conduction: the sudden start (theta = 0, top wall at 1 from t = 0), relative L2 error at
#   t = 0.5 and 1. Measured 1.13e-3 and 5.9e-4 (the start's discontinuity dominates before:
#   5.9e-3 at t = 0.1): bound 1.4e-3. max |u| from t = 0.1 on (the stable stratification must
#   stay at rest; the sudden start gives 2.5e-3 in its first steps): measured 3.2e-5, bound 1e-4.
#   A buoyancy put into u* instead of the projection gives 3e-3 throughout. The top wall's heat
#   flux at t = 1: measured 0.42% above the series' gradient, bound 0.5%.
# - conduction_smooth: started from the series at t = 0.1, errors at t = 0.2, 0.5 and 1.
#   Measured 1.05e-3, 6.6e-4, 3.9e-4: bound 1.3e-3.
FOREACH(_ranks 1 2)
  ADD_TEST(NAME temperature/conduction.mpirun=${_ranks}
    COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/benchmarks/temperature_conduction.py
            --binary $<TARGET_FILE:veisph> --resolutions 30 --ranks ${_ranks} --no-csv --times 0.5,1.0
            --error-bound 1.4e-3 --speed-bound 1e-4 --flux-bound 5e-3)
  ADD_TEST(NAME temperature/conduction_smooth.mpirun=${_ranks}
    COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/benchmarks/temperature_conduction.py
            --binary $<TARGET_FILE:veisph> --resolutions 30 --ranks ${_ranks} --no-csv --start-time 0.1
            --times 0.2,0.5,1.0 --error-bound 1.3e-3 --speed-bound 1e-4)
  SET_TESTS_PROPERTIES(temperature/conduction.mpirun=${_ranks} temperature/conduction_smooth.mpirun=${_ranks}
                       PROPERTIES LABELS "temperature" TIMEOUT 600)
ENDFOREACH()
# - annulus: steady conduction between concentric circles at fixed temperatures (annulus.prm,
#   check_annulus.py at dx = 1/20, 10 particles across the gap): the curved thermal mirrors.
#   Measured relative L2 2.0e-4, heat fluxes +0.04% (inner) and +0.09% (outer): bound 2.3e-4 and 0.2%.
FOREACH(_ranks 1 2)
  ADD_TEST(NAME temperature/annulus.mpirun=${_ranks}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_annulus.py $<TARGET_FILE:veisph> ${_ranks}
            ${CMAKE_CURRENT_SOURCE_DIR}/annulus.prm ${CMAKE_SOURCE_DIR} 0.05 2.3e-4)
  SET_TESTS_PROPERTIES(temperature/annulus.mpirun=${_ranks} PROPERTIES LABELS "temperature" TIMEOUT 300)
ENDFOREACH()
# - heated_cavity: the differentially heated cavity of de Vahl Davis (1983) at Ra = 1e4,
#   dx = 1/40, to t = 40 (prm/heated_cavity.prm through benchmarks/heated_cavity.py): the mean
#   Nusselt number of each wall over 30 <= t <= 40 against 2.243. Measured -0.26% (1 rank) and
#   -0.24% (2 ranks): bound 0.5%. (n . grad theta from the first layer's SPH gradient instead of
#   the anchored fit gives -5.5%.)
FOREACH(_ranks 1 2)
  ADD_TEST(NAME temperature/heated_cavity.mpirun=${_ranks}
    COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/benchmarks/heated_cavity.py --binary $<TARGET_FILE:veisph>
            --rayleigh 1e4 --spacings 40 --end-time 40 --window 10 --ranks ${_ranks} --no-csv
            --error-bound 5e-3)
  SET_TESTS_PROPERTIES(temperature/heated_cavity.mpirun=${_ranks} PROPERTIES LABELS "temperature" TIMEOUT 600)
ENDFOREACH()
# - rayleigh_benard_onset: the onset of Rayleigh-Benard convection between rigid walls from the
#   growth rate of a seeded mode (benchmarks/rayleigh_benard_onset.py, doc/benchmarks.md
#   "Temperature: Rayleigh-Benard onset"), dx = 1/32, Ra = 1680 and 1740 (-1.6% and +1.9% of
#   1707.76), to t = 50: the growth rate must change sign between them (measured on 1 rank
#   -0.0045 and +0.0062). Two runs of about 40 s each per rank count.
FOREACH(_ranks 1 2)
  ADD_TEST(NAME temperature/rayleigh_benard_onset.mpirun=${_ranks}
    COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/benchmarks/rayleigh_benard_onset.py --binary $<TARGET_FILE:veisph>
            --ra 1680,1740 --spacings 0.03125 --end-time 50 --ranks ${_ranks} --no-csv --check-bracket 0.03
            --workdir ${CMAKE_CURRENT_BINARY_DIR}/rayleigh_benard_onset.mpirun=${_ranks})
  SET_TESTS_PROPERTIES(temperature/rayleigh_benard_onset.mpirun=${_ranks} PROPERTIES LABELS "temperature;slow"
                       TIMEOUT 900)
ENDFOREACH()
