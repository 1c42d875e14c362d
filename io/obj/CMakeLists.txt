# Wavefront OBJ triangle meshes, groups as surface labels (mesh-file worlds).
vantage_library(NAME io_obj PART_OF io DEPS vantage::io_core)
