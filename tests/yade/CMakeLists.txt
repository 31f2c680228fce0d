# YADE-level tests: pytest under Debian's python3, YADE booted from the build tree's
# prefix (libhmsph.so and the test-only ABI probe plugin next to Debian's plugins).
add_library(hmsph_abiprobe SHARED AbiProbe.cpp)
target_link_libraries(hmsph_abiprobe PRIVATE hmsph_yade_abi)
target_link_options(hmsph_abiprobe PRIVATE -Wl,--no-undefined)
set_target_properties(hmsph_abiprobe PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${HMSPH_PREFIX_LIBDIR})

set(HMSPH_YADE_TEST_ENV
  "YADE_PREFIX=${HMSPH_PREFIX}"
  "PYTHONPATH=${YADE_PY_DIR}:${PROJECT_SOURCE_DIR}/py"
  "OMP_NUM_THREADS=2")
add_test(NAME yade-pytest
  COMMAND ${HMSPH_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
          --ignore=${CMAKE_CURRENT_SOURCE_DIR}/test_sph_cantilever.py
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(yade-pytest PROPERTIES ENVIRONMENT "${HMSPH_YADE_TEST_ENV}" TIMEOUT 3600 COST 2000)
# The undamped cantilever over ten periods (about 100k steps) and at 8 particles across:
# the longest tests, one ctest entry each on one thread, so that `ctest -j2` runs them
# side by side (COST: ctest starts them first).
set(one_thread ${HMSPH_YADE_TEST_ENV})
list(TRANSFORM one_thread REPLACE "^OMP_NUM_THREADS=.*" "OMP_NUM_THREADS=1")
set(cantilever_cases energy period)
set(cantilever_tests ten_periods eight_particles) # pytest -k of each
foreach(case select IN ZIP_LISTS cantilever_cases cantilever_tests)
  add_test(NAME yade-cantilever-${case}
    COMMAND ${HMSPH_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/test_sph_cantilever.py -k ${select}
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(yade-cantilever-${case} PROPERTIES ENVIRONMENT "${one_thread}" TIMEOUT 5000 COST 10000)
endforeach()
# The validation runner's quick variant: coarse bars of 9, 12 and 15 mm, the thickness
# trend asserted (scripts/validate.py --quick).
add_test(NAME validate-quick
  COMMAND ${PROJECT_BINARY_DIR}/yade-hmsph -n -x ${PROJECT_SOURCE_DIR}/scripts/validate.py --quick
          --out ${PROJECT_BINARY_DIR}/validate-quick --redo
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(validate-quick PROPERTIES TIMEOUT 3600 COST 1000)
