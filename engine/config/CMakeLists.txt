# One TOML configuration with the paper's Table I defaults (toml++).
vantage_library(NAME config PART_OF engine
  DEPS tomlplusplus::tomlplusplus)
