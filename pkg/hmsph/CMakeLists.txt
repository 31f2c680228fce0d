# libhmsph.so: the YADE plugin. Links against Debian's libyade.so and libpkg_common.so
# (Sphere lives there) through the hand-written declarations of pkg/hmsph/yade/.

file(GLOB HMSPH_ABI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/yade/*.cpp)
file(GLOB HMSPH_PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

# The YADE interface layer, shared by the plugin and the test-only ABI probe.
add_library(hmsph_yade_abi STATIC ${HMSPH_ABI_SOURCES})
target_include_directories(hmsph_yade_abi PUBLIC ${PROJECT_SOURCE_DIR}/pkg)
target_compile_definitions(hmsph_yade_abi PUBLIC ${HMSPH_EIGEN_DEFINITIONS})
target_link_libraries(hmsph_yade_abi PUBLIC
  Eigen3::Eigen Boost::python311 Boost::serialization Python3::Python
  ${YADE_LIBRARY} ${YADE_PKG_COMMON_LIBRARY})
target_compile_options(hmsph_yade_abi PUBLIC -Wall -Wextra)

find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)

add_library(hmsph SHARED ${HMSPH_PLUGIN_SOURCES})
target_link_libraries(hmsph PRIVATE hmsph_yade_abi hmsph_physics OpenMP::OpenMP_CXX VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
# Every symbol the plugin needs must resolve against Debian's libraries now, not at
# YADE's start-up (where a missing one aborts YADE).
target_link_options(hmsph PRIVATE -Wl,--no-undefined)
set_target_properties(hmsph PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${HMSPH_PREFIX_LIBDIR})

# Run from the build tree without installing: a YADE prefix whose plugin directory
# holds links to Debian's plugins plus libhmsph.so (YADE loads every lib*.so there).
file(MAKE_DIRECTORY ${HMSPH_PREFIX_LIBDIR})
file(GLOB _yade_entries LIST_DIRECTORIES true ${YADE_LIB_DIR}/*)
foreach(_entry ${_yade_entries})
  get_filename_component(_name ${_entry} NAME)
  # an installed hmsph must not be linked in: the build writes its own library here
  if(_name MATCHES "^libhmsph")
    continue()
  endif()
  if(NOT EXISTS ${HMSPH_PREFIX_LIBDIR}/${_name})
    file(CREATE_LINK ${_entry} ${HMSPH_PREFIX_LIBDIR}/${_name} SYMBOLIC)
  endif()
endforeach()
# yade-batch, under YADE_PREFIX, runs <prefix>/bin/yade-double: Debian's executable.
get_filename_component(_yade_real ${YADE_EXECUTABLE} REALPATH)
file(MAKE_DIRECTORY ${HMSPH_PREFIX}/bin)
if(NOT EXISTS ${HMSPH_PREFIX}/bin/yade-double)
  file(CREATE_LINK ${_yade_real} ${HMSPH_PREFIX}/bin/yade-double SYMBOLIC)
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/yade-hmsph.in ${PROJECT_BINARY_DIR}/yade-hmsph @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

# Installation: the plugin where YADE loads plugins, the Python package where
# Debian's python3 (and so yade) imports from.
execute_process(COMMAND ${HMSPH_SYSTEM_PYTHON} -c "import site; print(site.getsitepackages()[0])"
  OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(HMSPH_PYTHON_INSTALL_DIR "${_site}" CACHE PATH "Where `cmake --install` puts the Python package hmsph")
install(TARGETS hmsph LIBRARY DESTINATION ${YADE_LIB_DIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/py/hmsph DESTINATION ${HMSPH_PYTHON_INSTALL_DIR}
  PATTERN __pycache__ EXCLUDE)
