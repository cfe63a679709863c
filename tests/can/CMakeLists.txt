# tests for can
