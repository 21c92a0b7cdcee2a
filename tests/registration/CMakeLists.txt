# tests for registration are listed here as they land
