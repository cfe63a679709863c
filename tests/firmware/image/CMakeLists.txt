# firmware/image: the flight image's start-up configuration (parsed on the host too: windhover-pil
# writes the same command line).
windhover_test(windhover_image_config_tests
  SOURCES test_image_config.cpp
  LIBS windhover_image_config
  LABELS unit)
