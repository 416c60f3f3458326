# SPDX-License-Identifier: MPL-2.0
# CTest install.consumer (cmake -P): install BUILD_DIR into WORK_DIR/prefix, configure and
# build SOURCE_DIR/examples/cpp against it, run the program; its output is what the test checks.
file(REMOVE_RECURSE ${WORK_DIR})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
foreach(f include/isosym/symmetry.hpp lib/cmake/isosym/isosymConfig.cmake bin/isosym)
  if(NOT EXISTS ${WORK_DIR}/prefix/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/cpp -B ${WORK_DIR}/consumer -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run(${WORK_DIR}/consumer/symmetry_group)
set(consumer_output "${last_output}")
# The installed CLI bundles the viewer into a report (from PREFIX/share/isosym/web when the build
# tree is gone: checked by hand, as the build tree is here).
run(${WORK_DIR}/prefix/bin/isosym generate pentapus -o ${WORK_DIR}/pentapus.off)
run(${WORK_DIR}/prefix/bin/isosym detect ${WORK_DIR}/pentapus.off --out ${WORK_DIR}/detect -q)
run(${CMAKE_COMMAND} -E env ISOSYM_WEB_DIR= ${WORK_DIR}/prefix/bin/isosym report ${WORK_DIR}/detect)
if(NOT EXISTS ${WORK_DIR}/detect/report_files/viewer.js)
  message(FATAL_ERROR "the installed CLI's report has no viewer: ${last_output}")
endif()
message("${consumer_output}")
