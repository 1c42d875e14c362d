# Scenario tests: whole sessions on simulated worlds (acceptance; `ctest -LE
# acceptance` leaves them out of the fast loop).
vantage_test(NAME engine_session LABELS acceptance
  DEPS vantage::engine_session vantage::engine_explore vantage::simulation vantage::session_log vantage::drivers_sim TBB::tbb)
