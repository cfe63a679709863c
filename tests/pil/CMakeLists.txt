# Processor-in-the-loop: the Cortex-M7 image (cmake --build --preset cortex-m7, which
# tools/test.sh runs first) flies the default scenario in QEMU against the host plant; its
# metrics must be within 1 % of windhover-sim's for the same flags.
add_test(NAME pil.default_scenario_matches_sitl
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_pil.py $<TARGET_FILE:windhover-pil>
          --estimator nominal --duration 15)
set_tests_properties(pil.default_scenario_matches_sitl PROPERTIES LABELS "pil" TIMEOUT 300)

# windhover-replay --target cortex-m7: a golden trace (3 s) replayed open loop through the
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
