# hmsph physics core: plain C++17 over Eigen, no YADE type.
add_library(hmsph_physics STATIC
  cohesive_law.cpp
  elasticity.cpp
  fracturing_particle.cpp
  interface.cpp
  kernels.cpp
  material.cpp
  moisture.cpp
  sph.cpp)
# Headers are included as "hmsph/physics/<name>.hpp".
target_include_directories(hmsph_physics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(hmsph_physics PUBLIC Eigen3::Eigen)
# The YADE plugin linking this library uses YADE's Eigen configuration; so must we.
target_compile_definitions(hmsph_physics PUBLIC ${HMSPH_EIGEN_DEFINITIONS})
target_compile_features(hmsph_physics PUBLIC cxx_std_17)
target_compile_options(hmsph_physics PRIVATE -Wall -Wextra -Wpedantic)
