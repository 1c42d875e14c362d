# The driver interfaces the exploration loop calls (Laser, Turret, Base) and
# the pure-pursuit path geometry a base driver follows; header-only, over the
# data model (RawScan, PosePrior, DriveOutcome).
vantage_library(NAME drivers_core PART_OF drivers DEPS vantage::model)
