# tests for io are listed here as they land
