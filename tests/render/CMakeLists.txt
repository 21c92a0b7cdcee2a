# tests for render are listed here as they land
