add_subdirectory(physics)
if(HMSPH_BUILD_PLUGIN)
  add_subdirectory(abi)
  add_subdirectory(yade)
endif()

# The Python package's own tests (samples, materials, analysis, plots): no YADE needed.
add_test(NAME python-pytest
  COMMAND ${HMSPH_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(python-pytest PROPERTIES ENVIRONMENT "MPLBACKEND=Agg" TIMEOUT 600)

# One C++ style (.clang-format at the root): every C++ file of the project is formatted.
find_program(HMSPH_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(HMSPH_CLANG_FORMAT)
  file(GLOB_RECURSE HMSPH_CXX_SOURCES CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/pkg/*.cpp ${PROJECT_SOURCE_DIR}/pkg/*.hpp
    ${PROJECT_SOURCE_DIR}/tests/*.cpp ${PROJECT_SOURCE_DIR}/bench/*.cpp)
  add_test(NAME cpp-format COMMAND ${HMSPH_CLANG_FORMAT} --dry-run -Werror ${HMSPH_CXX_SOURCES})
endif()
