# The command from CTest, as GeographicLib tests its tools: run it, match its output, expect failure.
set(phase_dat "${ALLAN_TEST_DATA_DIR}/stable32/PHASE.DAT")

add_test(NAME cli_dev_phase_dat_table
         COMMAND allan_cli dev --input ${phase_dat} --kind phase --taus octave)
# Stable32: OADEV of PHASE.DAT at m = 1 is 2.9223e-01 with 999 terms, at m = 128 2.7674e-02 with 745
# (columns: m, tau, ci_lo, dev, ci_hi, alpha, method, edf, n, eq. 2).
set(cell "[^ ]+")
set_tests_properties(cli_dev_phase_dat_table PROPERTIES PASS_REGULAR_EXPRESSION
  " 1  +1.000000e\\+00  +${cell}  +2\\.922[0-9]*e-01  +${cell}  +${cell}  +${cell}  +${cell}  +999 .*128  +1.280000e\\+02  +${cell}  +2\\.767[0-9]*e-02  +${cell}  +${cell}  +${cell}  +${cell}  +745 ")

add_test(NAME cli_dev_phase_dat_totdev_interval
         COMMAND allan_cli dev --input ${phase_dat} --kind phase --stat totdev --alpha 0 --taus 2)
# Stable32 (α = 0): TOTDEV of PHASE.DAT at m = 2 is 2.0089e-01 within [1.9592e-01, 2.0625e-01] (to 3 digits here;
# the gtest checks 1e-3). Not m = 1: there SP 1065 Table 7 gives more degrees of freedom than the n terms allow.
set_tests_properties(cli_dev_phase_dat_totdev_interval PROPERTIES PASS_REGULAR_EXPRESSION
  " 2  +2.000000e\\+00  +1\\.95[0-9]*e-01  +2\\.008[0-9]*e-01  +2\\.06[0-9]*e-01  +0  +given ")

add_test(NAME cli_dev_nbs14_adev_json
         COMMAND allan_cli dev --input ${ALLAN_TEST_DATA_DIR}/stable32/nbs14_10point_freq.txt --stat adev --taus 2 --json)
# NIST SP 1065 p. 107: NBS14 10-point ADEV at τ = 2 is 115.8082.
set_tests_properties(cli_dev_nbs14_adev_json PROPERTIES PASS_REGULAR_EXPRESSION "\"dev\":115\\.808[12]")

add_test(NAME cli_help COMMAND allan_cli dev --help)
set_tests_properties(cli_help PROPERTIES PASS_REGULAR_EXPRESSION "--taus")

foreach(bad IN ITEMS "--stat;bogus" "--taus;0" "--kind;x" "--columns;0" "--ci;1" "--ci;0" "--alpha;3")
  string(REPLACE ";" "_" name "${bad}")
  string(REPLACE "-" "" name "${name}")
  add_test(NAME cli_dev_rejects_${name} COMMAND allan_cli dev --input ${phase_dat} ${bad})
  set_tests_properties(cli_dev_rejects_${name} PROPERTIES WILL_FAIL TRUE)
endforeach()
add_test(NAME cli_dev_rejects_missing_file COMMAND allan_cli dev --input ${phase_dat}.missing)
set_tests_properties(cli_dev_rejects_missing_file PROPERTIES WILL_FAIL TRUE)

# The quick start's demo (CMakeLists.txt, target demo): the analysis of the SPP hour and its two plots.
if(DEFINED ALLAN_DEMO_ARGS)
  add_test(NAME cli_demo COMMAND allan_cli ${ALLAN_DEMO_ARGS})
  set_tests_properties(cli_demo PROPERTIES PASS_REGULAR_EXPRESSION
                       "3600 epochs at 1 s.*accuracy \\[m\\].*  U .*noise model per axis.*  U     model.*Allan plot written to .*demo_allan_deviation.svg\nPSD plot written to")
endif()

# allan kalman: the table of the paper's Table 3 up-axis model at 1 s, Φ = e^{−1/175.4} = 0.994315…
add_test(NAME cli_kalman_table
         COMMAND allan_cli kalman --model "white(N=3.9e-3) + gm(tc=175.4, sigma=9.1e-3) + gm(tc=1240, sigma=9.3e-3)" --dt 1)
set_tests_properties(cli_kalman_table PROPERTIES PASS_REGULAR_EXPRESSION
  "2 states, R = 1\\.521000e-05.*gm +- +gm +tc=175\\.4 sigma=0\\.0091.*# Phi \\(2 x 2\\)\n +9\\.943150e-01 +0\\.000000e\\+00")
# Each must fail on its own fault: a step that is not positive, a flicker band narrower than two decades
# (given, or the default one cut short by --span), a bad SPEC, a missing --dt.
foreach(bad IN ITEMS "white(N=1);--dt;0" "white(N=1);--dt;-1" "flicker(B=1);--dt;1;--band;1,10"
                     "flicker(B=1);--dt;1;--span;500" "white(N=1)+;--dt;1" "white(N=1)")
  string(REPLACE "-1" "minus1" name "${bad}")
  string(REPLACE "+" "plus" name "${name}")
  string(REGEX REPLACE "[^A-Za-z0-9]+" "_" name "${name}")
  list(POP_FRONT bad spec)
  add_test(NAME cli_kalman_rejects_${name} COMMAND allan_cli kalman --model "${spec}" ${bad})
  set_tests_properties(cli_kalman_rejects_${name} PROPERTIES WILL_FAIL TRUE)
endforeach()
