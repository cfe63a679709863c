# Tests of firmware/, one folder per firmware folder (label unit; math also math).
add_subdirectory(math)
add_subdirectory(can)
add_subdirectory(nn)
add_subdirectory(estimation)
add_subdirectory(safety)
add_subdirectory(control)
add_subdirectory(trajectory)
add_subdirectory(image)
