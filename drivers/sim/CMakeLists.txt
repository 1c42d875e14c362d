# The simulated robot: Embree worlds (built-in and mesh files), the LMS-111 on
# its turret, the base with its localization prior.
vantage_library(NAME drivers_sim PART_OF drivers
  DEPS vantage::drivers_core vantage::model vantage::kernels_core vantage::io_obj vantage::io_ply
       embree TBB::tbb Eigen3::Eigen)
