# The exploration loop over the driver interfaces and the public Engine.
vantage_library(NAME engine_explore PART_OF engine
  DEPS vantage::api vantage::drivers_core)
