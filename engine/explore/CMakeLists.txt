# The exploration loop over the driver interfaces (Laser, Turret, Base).
vantage_library(NAME engine_explore PART_OF engine
  DEPS vantage::engine_session vantage::drivers_core)
