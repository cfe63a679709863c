# The layering (docs/architecture.md, "What may include what"): every include of firmware/,
# hal/ and sitl/ checked on the tree, and the checker shown to refuse a violating tree.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME house.layers
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/cmake/check_layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME house.layers_checker_refuses
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_check_layers.py)
set_tests_properties(house.layers house.layers_checker_refuses PROPERTIES LABELS "house;unit")
