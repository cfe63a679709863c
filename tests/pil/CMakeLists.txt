# Processor-in-the-loop: the Cortex-M7 image (cmake --build --preset cortex-m7, which
# tools/test.sh runs first) flies the default scenario in QEMU against the host plant; its
# metrics must be within 1 % of windhover-sim's for the same flags.
add_test(NAME pil.default_scenario_matches_sitl
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_pil.py $<TARGET_FILE:windhover-pil>
          --estimator nominal --duration 15)
set_tests_properties(pil.default_scenario_matches_sitl PROPERTIES LABELS "pil" TIMEOUT 300)
# The same on real sensors: the image reassembles the DroneCAN sensor messages and runs the EKF
# (firmware/app/nav_input.*; docs/estimator.md). About 30 s of QEMU each.
foreach(profile mocap gnss)
  add_test(NAME pil.sensors_${profile}_matches_sitl
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_pil.py $<TARGET_FILE:windhover-pil>
            --estimator neuro --sensors ${profile} --duration 15)
  set_tests_properties(pil.sensors_${profile}_matches_sitl PROPERTIES LABELS "pil" TIMEOUT 300)
endforeach()

# windhover-replay --target cortex-m7: a golden trace (3 s, neuro 5 s) replayed open loop through the
# Cortex-M7 image in QEMU; every RawCommand as recorded and as the host replay sends it. And
# one recorded command changed by one LSB: found at its tick, the image still equal to the host.
# About 7 s (nominal), 14 s (neuro) and 3 s of QEMU.
foreach(golden nominal neuro)
  add_test(NAME pil.replay_image_${golden}
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_replay_image.py $<TARGET_FILE:windhover-replay>
            ${PROJECT_SOURCE_DIR}/tests/data/golden/${golden}.log)
  set_tests_properties(pil.replay_image_${golden} PROPERTIES LABELS "pil;replay" TIMEOUT 120)
endforeach()
add_test(NAME pil.replay_image_one_lsb
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_replay_image.py $<TARGET_FILE:windhover-replay>
          ${PROJECT_SOURCE_DIR}/tests/data/golden/nominal.log --one-lsb)
set_tests_properties(pil.replay_image_one_lsb PROPERTIES LABELS "pil;replay" TIMEOUT 120)
add_test(NAME pil.replay_image_crowded_tick
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_replay_image.py $<TARGET_FILE:windhover-replay>
          ${PROJECT_SOURCE_DIR}/tests/data/golden/nominal.log --crowded-tick)
set_tests_properties(pil.replay_image_crowded_tick PROPERTIES LABELS "pil;replay" TIMEOUT 60)

# The floating-point contract (docs/floating-point.md): a 60 s flight recorded now (neuro; the
# sine payload and sine wind, and the payload and wind steps), replayed through the Cortex-M7
# image: all 6000 RawCommands equal to the recording and to the host replay, bit for bit. About
# 6 minutes of QEMU each on a loaded machine.
foreach(case IN ITEMS "sine;sine" "step;step")
  list(GET case 0 payload)
  list(GET case 1 wind)
  add_test(NAME pil.replay_image_60s_${payload}_payload_${wind}_wind
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_long_replay.py $<TARGET_FILE:windhover-sim>
            $<TARGET_FILE:windhover-replay> 6000
            --estimator neuro --payload ${payload} --wind ${wind} --duration 60)
  set_tests_properties(pil.replay_image_60s_${payload}_payload_${wind}_wind PROPERTIES
    LABELS "pil;replay;slow" TIMEOUT 1800)
endforeach()
# The same contract on real sensors (issue 22): a neuro gnss flight with the payload step,
# long enough for the three networks to train and go online and for the EKF to fuse GNSS fixes,
# barometer and magnetometer all through it (15 s), recorded now and replayed through the image
# (its EKF in the flight task): every RawCommand equal, bit for bit (1 499: tick 0 has no IMU
# interval yet, so no command).
add_test(NAME pil.replay_image_gnss_neuro_payload_step
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_long_replay.py $<TARGET_FILE:windhover-sim>
          $<TARGET_FILE:windhover-replay> 1499
          --sensors gnss --estimator neuro --payload step --wind none --duration 15)
set_tests_properties(pil.replay_image_gnss_neuro_payload_step PROPERTIES
  LABELS "pil;replay;slow" TIMEOUT 1200 COST 300)

# The real-time PIL run (docs/timing.md, "Real-time PIL"): the image in timer mode, the plant on
# the host's clock, the 15 s neuro payload step, then the lockstep PIL run of the same flight.
# Slowed down ten times (--time-scale 10: 100 ms SysTick and plant periods): this machine's
# emulated UART carries a period's sensor frames in ~31 ms (tools/scripts/pil/uart_rate.py), so
# a 10 ms run cannot keep up. Bounds (check_realtime.py), on what held in every run measured:
# no late command by the image's own SysTick stamps, every tick commanded once, at least 1350
# of 1500 ticks on time by the host's clock too (measured 1497, 1499 and 1495 at load 4-13).
# MSE_T is reported, not bounded: it follows the sensor frames the image missed, which follow
# the host's load (measured 1.0014, 3.2 and 72 times the lockstep run's; timing.md).
# RUN_SERIAL: a wall-clock test shares the machine with no other test.
add_test(NAME pil.realtime_payload_step
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_realtime.py $<TARGET_FILE:windhover-pil>
          --min-on-time 1350 --estimator neuro --payload step --duration 15
          --time-scale 10 --plant-phase 0.2)
set_tests_properties(pil.realtime_payload_step PROPERTIES LABELS "pil" TIMEOUT 900 COST 220 RUN_SERIAL TRUE)

# windhover-pil --realtime's summary (tools/lib/pil/realtime_flight.hpp) on hand-made records.
windhover_test(windhover_pil_tests
  SOURCES test_realtime_summary.cpp
  LIBS windhover_pil
  LABELS unit)
