# The data model and, later, the Session that owns all state.
vantage_library(NAME engine_core PART_OF engine
  DEPS vantage::kernels Eigen3::Eigen)
