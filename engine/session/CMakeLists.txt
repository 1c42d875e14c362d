# The Session: ingest (points, register, analyse, project, navmap), plan, state.
vantage_library(NAME engine_session PART_OF engine
  DEPS vantage::model vantage::config vantage::engine_analysis vantage::engine_grid
       vantage::engine_registration Eigen3::Eigen)
