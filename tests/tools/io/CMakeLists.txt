# tools/lib/io: the candump log reader and writer, and its interoperability with python-can.
windhover_test(windhover_candump_tests
  SOURCES test_candump_log.cpp
  LIBS windhover_candump windhover_can
  LABELS unit)

# Interoperability with python-can (Debian python3-can), an independent candump implementation.
# Fails when python-can is not installed (tests/tools/io/python_can.py): it never skips.
add_executable(windhover_candump_interop_tool candump_interop_tool.cpp)
target_link_libraries(windhover_candump_interop_tool PRIVATE windhover_can windhover_candump windhover_warnings)
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME candump_python_can_interop
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_python_can.py
            $<TARGET_FILE:windhover_candump_interop_tool>
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(candump_python_can_interop PROPERTIES LABELS "interop")
endif()

