# tests for polycut are listed here as they land
