# cmake -DBUILD=... -DSOURCE=... -DWORK=... -DCXX=... -DEIGEN=... -DVANTAGE=... -P installed_package.cmake
# Installs the built tree into a scratch prefix, checks the installed public
# header's include closure, configures and builds drivers/example against the
# prefix with find_package(vantage), runs it, and compares its report.json
# with `vantage explore`'s for the same world and seed (outside `timing`).
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
endfunction()

file(REMOVE_RECURSE "${WORK}")
set(prefix "${WORK}/prefix")
run_step("cmake --install" "${CMAKE_COMMAND}" --install "${BUILD}" --prefix "${prefix}")
run_step("the installed header check" "${CMAKE_COMMAND}" -DCXX=${CXX}
         "-DINCLUDES=${prefix}/include|${prefix}/include/vantage|${EIGEN}" -DWORK=${WORK}/header -P "${CMAKE_CURRENT_LIST_DIR}/check_public_header.cmake")
run_step("configuring the example against the package" "${CMAKE_COMMAND}" -S "${SOURCE}/drivers/example"
         -B "${WORK}/example-build" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}")
run_step("building the example" "${CMAKE_COMMAND}" --build "${WORK}/example-build")
set(args --world simple --seed 3 --max-scans 4)
run_step("the example controller" "${WORK}/example-build/example_controller" ${args} --out "${WORK}/example")
run_step("vantage explore" "${VANTAGE}" explore ${args} --quiet --out "${WORK}/cli")
foreach(side example cli)
  file(READ "${WORK}/${side}/report.json" json)
  string(JSON json REMOVE "${json}" timing)
  set(${side} "${json}")
endforeach()
if(NOT example STREQUAL cli)
  message(FATAL_ERROR "the example's report.json differs from vantage explore's outside timing:\n${example}\n---\n${cli}")
endif()
foreach(file model.ply navmap.pgm navmap.yaml trajectory.csv)
  file(SHA256 "${WORK}/example/${file}" a)
  file(SHA256 "${WORK}/cli/${file}" b)
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "the example's ${file} differs from vantage explore's")
  endif()
endforeach()
message("the example controller, built against the installed package, gives vantage explore's outputs")
