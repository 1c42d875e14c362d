# Whole-file reads and crash-safe whole-file writes (a temporary beside the
# target, fsynced, renamed over it) that every writer of outputs uses.
vantage_library(NAME io_core PART_OF io)
