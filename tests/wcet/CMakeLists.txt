# windhover-wcet: the host JSON keys and orderings (no timing is asserted), and the
# Cortex-M7 instruction counts (they repeat exactly, so they are what tests check).
set(WCET_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check_wcet.sh)
add_test(NAME wcet.host_json COMMAND ${WCET_CHECK} host-json $<TARGET_FILE:windhover-wcet>)
set_tests_properties(wcet.host_json PROPERTIES LABELS "wcet" TIMEOUT 300)
# A sensor profile's stream (the plant's sensor messages, the flight task on its EKF) replays on
# the host with every rotor command as recorded, the EKF's stages timed.
foreach(profile mocap gnss)
  add_test(NAME wcet.host_sensors_${profile} COMMAND ${WCET_CHECK} host-sensors $<TARGET_FILE:windhover-wcet> ${profile})
  set_tests_properties(wcet.host_sensors_${profile} PROPERTIES LABELS "wcet" TIMEOUT 300)
endforeach()

# On the Cortex-M7 image in QEMU: two runs give identical instruction counts, and every phase of
# every tick stays within the configuration's budget [instructions per tick]: the measured worst
# tick of the stream plus about 5 % (docs/timing.md); the failsafe's tick guard (firmware/safety)
# costs about 1 060 instructions of every tick. The paper's configuration (neuro) is far
# above the 480 000 target (docs/timing.md says why).
# The image is built in the cortex-m7 preset's tree (tools/test.sh builds that tree first; the
# fixture configures and builds it when it is missing or stale).
set(WCET_IMAGE ${PROJECT_SOURCE_DIR}/build-cortex-m7/bin/windhover-wcet-image.elf)
add_test(NAME wcet.image_build COMMAND ${PROJECT_SOURCE_DIR}/tools/scripts/wcet/build-image.sh)
set_tests_properties(wcet.image_build PROPERTIES LABELS "wcet;image" TIMEOUT 1200 FIXTURES_SETUP wcet_image)
add_test(NAME wcet.cortex_m7_repeatable
  COMMAND ${WCET_CHECK} repeatable $<TARGET_FILE:windhover-wcet> ${WCET_IMAGE})
set_tests_properties(wcet.cortex_m7_repeatable PROPERTIES LABELS "wcet;image" TIMEOUT 600
  FIXTURES_REQUIRED wcet_image)
# Measured worst 13 965 (nominal), 13 929 (oracle), 15 008 (dob), 15 158 (rls) since the EKF's
# stages in the probe (464 instructions per tick with every stage entered, 294 before), the
# control and learning parts and the sensor-health classes (12 923 / 13 956 / 14 107 for
# nominal / dob / rls and budgets 13 500 / 13 500 / 14 600 / 14 750 before; not split per change).
foreach(cfg IN ITEMS "nominal;14600" "oracle;14600" "dob;15700" "rls;15850")
  list(GET cfg 0 est)
  list(GET cfg 1 budget)
  add_test(NAME wcet.budget_${est}
    COMMAND ${WCET_CHECK} budget $<TARGET_FILE:windhover-wcet> ${WCET_IMAGE} ${est} ${budget})
  set_tests_properties(wcet.budget_${est} PROPERTIES LABELS "wcet;image" TIMEOUT 600
    FIXTURES_REQUIRED wcet_image)
endforeach()
# The default (no schedule flag: the period schedule, estimation/schedule.hpp), as a user runs
# it: `windhover-wcet --target cortex-m7 --json`. Its worst period (the tick, its online learning
# and the training units) within half of Ts at 480 MHz, 2 400 000 instructions, every command
# within 48 000 (100 us), and the networks trained in the stream (so the bound is not idle's).
add_test(NAME wcet.default_fits_the_period
  COMMAND ${WCET_CHECK} default $<TARGET_FILE:windhover-wcet> ${WCET_IMAGE} 2400000 48000)
set_tests_properties(wcet.default_fits_the_period PROPERTIES LABELS "wcet;image" TIMEOUT 600
  FIXTURES_REQUIRED wcet_image)
# The coarse schedule (4 whole-batch units per tick, the factorisation in one), still
# selectable: far above the period (docs/timing.md says why).
add_test(NAME wcet.budget_neuro_coarse
  COMMAND ${WCET_CHECK} budget $<TARGET_FILE:windhover-wcet> ${WCET_IMAGE} neuro 6300000 --schedule coarse)
set_tests_properties(wcet.budget_neuro_coarse PROPERTIES LABELS "wcet;image" TIMEOUT 600
  FIXTURES_REQUIRED wcet_image)
# The fine cut (docs/timing.md): the offline training in 4-row accumulate units, 10-row trial
# units, 20 000 multiply-adds of LDL' per unit, one unit per tick, at most 9 online mu trials per
# tick. Its networks are ready only after 20-55 s, so the stream is two 60 s episodes (plain,
# stuck); the budget is the measured worst plus 5 %: 514 546 since the stuck episode's velocity
# reading follows the reference (the D terms on measured rates), which keeps the wind networks
# at all 4 mu trials while a training unit runs (470 652 before: above the 480 000 target now).
add_test(NAME wcet.budget_neuro_fine
  COMMAND ${WCET_CHECK} budget $<TARGET_FILE:windhover-wcet> ${WCET_IMAGE} neuro 540000
          --schedule coarse --batch-rows 4 --batch-trial-rows 10 --batch-factor-macs 20000 --batch-units 1
          --online-trials 9 --duration 60 --ticks 12000 --episodes plain,stuck)
set_tests_properties(wcet.budget_neuro_fine PROPERTIES LABELS "wcet;image" TIMEOUT 600
  FIXTURES_REQUIRED wcet_image)
# The packed fine cut (docs/timing.md, "Packing the units"): 4-row accumulate, 10-row trial and
# 10 000-multiply-add LDL' units, as many per tick as their counted cost fits into 460 000
# instructions after the tick's online learning; at most 9 online mu trials per tick. Its
# networks are ready after 7-20 s, so the stream is two 30 s episodes (plain, stuck); the budget
# is the 480 000-instruction target (measured worst 441 489).
add_test(NAME wcet.budget_neuro_packed
  COMMAND ${WCET_CHECK} budget $<TARGET_FILE:windhover-wcet> ${WCET_IMAGE} neuro 480000
          --batch-rows 4 --batch-trial-rows 10 --batch-factor-macs 10000 --batch-tick-budget 460000
          --online-trials 9 --duration 30 --ticks 6000 --episodes plain,stuck)
set_tests_properties(wcet.budget_neuro_packed PROPERTIES LABELS "wcet;image" TIMEOUT 600
  FIXTURES_REQUIRED wcet_image)
# Learning after the command (docs/timing.md, "Learning after the command"): the flight task
# sends the rotor command before the estimators learn, so the command's latency is the tick up
# to the send. Its budget on the paper's configuration: measured worst + 5 %, under the 48 000
# instructions of 100 us at 480 MHz: 28 120 with the rls bootstrap, now the default (its
# estimate and the blend run in the control part before the command: 26 780 with --bootstrap
# none; docs/estimators.md "Bootstrap"); 25 547 and a budget of 26 900 with the two entry points
# alone (docs/timing.md, "Pre-emptible learning"), 24 217 and 24 600 before them.
add_test(NAME wcet.latency_neuro
  COMMAND ${WCET_CHECK} latency $<TARGET_FILE:windhover-wcet> ${WCET_IMAGE} neuro 29500)
set_tests_properties(wcet.latency_neuro PROPERTIES LABELS "wcet;image" TIMEOUT 600
  FIXTURES_REQUIRED wcet_image)
# The floating-point contract (docs/floating-point.md): every rotor command of the image's 4 500
# ticks equal to the host recording's, bit for bit.
add_test(NAME wcet.cortex_m7_commands_equal_host
  COMMAND ${WCET_CHECK} commands $<TARGET_FILE:windhover-wcet> ${WCET_IMAGE})
set_tests_properties(wcet.cortex_m7_commands_equal_host PROPERTIES LABELS "wcet;image" TIMEOUT 900
  FIXTURES_REQUIRED wcet_image)
# Real sensors (issue 22): the stream of the gnss profile's messages (RawIMU, Fix2, barometer,
# magnetometer; plain episodes, the flight task on its EKF and the three networks), on the
# default schedule. The bounds of issue 22: the period's whole work within 2 400 000 instructions
# and every command within 48 000, with the EKF's stages and the training all run
# (docs/timing.md, "The EKF's stages"). And the image's rotor commands equal to the host's.
add_test(NAME wcet.gnss_fits_the_period
  COMMAND ${WCET_CHECK} sensors $<TARGET_FILE:windhover-wcet> ${WCET_IMAGE} gnss 2400000 48000)
set_tests_properties(wcet.gnss_fits_the_period PROPERTIES LABELS "wcet;image" TIMEOUT 900
  FIXTURES_REQUIRED wcet_image)
add_test(NAME wcet.gnss_commands_equal_host
  COMMAND ${WCET_CHECK} commands $<TARGET_FILE:windhover-wcet> ${WCET_IMAGE} --sensors gnss)
set_tests_properties(wcet.gnss_commands_equal_host PROPERTIES LABELS "wcet;image" TIMEOUT 900
  FIXTURES_REQUIRED wcet_image)
