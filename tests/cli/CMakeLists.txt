# tests for cli are listed here as they land
