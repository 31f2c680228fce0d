# Unit tests of the physics core (GoogleTest). Run: ctest --test-dir <build> -R physics
add_executable(hmsph_physics_tests
  test_cohesive_law.cpp
  test_elasticity.cpp
  test_fracturing_particle.cpp
  test_interface.cpp
  test_kernels.cpp
  test_material.cpp
  test_moisture.cpp
  test_sph.cpp)
target_link_libraries(hmsph_physics_tests PRIVATE hmsph_physics GTest::gtest_main)
target_compile_options(hmsph_physics_tests PRIVATE -Wall -Wextra)
include(GoogleTest)
gtest_discover_tests(hmsph_physics_tests TEST_PREFIX "physics." DISCOVERY_TIMEOUT 60)
