# Scenario tests: registration of simulated stops against their true poses (acceptance).
vantage_test(NAME engine_registration LABELS acceptance DEPS vantage::engine_registration vantage::drivers_sim)
