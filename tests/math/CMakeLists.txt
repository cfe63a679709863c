# tests for math
