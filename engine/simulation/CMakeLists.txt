# A simulated run's configuration (the engine's keys and the simulator's
# [sim]) and the simulated robot it describes.
vantage_library(NAME simulation PART_OF engine
  DEPS vantage::config vantage::drivers_sim vantage::kernels_core)
