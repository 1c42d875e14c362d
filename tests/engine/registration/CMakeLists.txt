vantage_test(NAME engine_registration DEPS vantage::engine_registration vantage::drivers_sim)
