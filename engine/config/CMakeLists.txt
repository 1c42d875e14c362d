# The engine's configuration: one Config of the stages' own parameter structs,
# the table binding every TOML key to one field, derive(), and the TOML reader
# and writer (toml++) every key table goes through.
vantage_library(NAME config PART_OF engine
  DEPS vantage::model vantage::engine_analysis vantage::engine_grid vantage::engine_registration
       tomlplusplus::tomlplusplus)
