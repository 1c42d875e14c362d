# The 2D information grid (SoA cells, zone CSR, per-scan summaries, Embree
# occluder scene) and the next-best-view planner over it.
vantage_library(NAME engine_grid PART_OF engine
  DEPS vantage::model vantage::kernels_planning embree)
