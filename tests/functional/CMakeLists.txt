# tests for functional
