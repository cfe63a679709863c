# tests for hal: the SLCAN codec and port (pure code, on the host), the image's configuration.
windhover_test(windhover_hal_tests
  SOURCES test_slcan_codec.cpp test_slcan_port.cpp test_image_config.cpp test_hex.cpp
  LIBS windhover_hal_slcan windhover_image_config
  LABELS unit)
