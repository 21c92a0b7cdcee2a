# tests for skeleton are listed here as they land
