# The driver interfaces the session loop calls (Laser, Turret, Base); header-only.
vantage_library(NAME drivers_core PART_OF drivers DEPS vantage::engine_core)
