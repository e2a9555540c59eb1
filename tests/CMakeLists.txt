# ctest: every test asserts real outcomes. Tests that read ../shared/data skip
# (GTEST_SKIP, saying so) where it is absent.
set(VPBENCH_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared test data (optional)")
add_executable(vpbench_tests
  test_mesh.cpp test_visibility.cpp test_instance.cpp test_solvers.cpp test_rl.cpp test_render.cpp test_cli.cpp test_campaign.cpp test_tours.cpp test_explore.cpp test_limits.cpp test_determinism.cpp test_exact.cpp test_hostile.cpp test_architecture.cpp)
target_link_libraries(vpbench_tests PRIVATE vpexplore vpcampaign vprender GTest::gtest_main ZLIB::ZLIB TBB::tbb PkgConfig::CBC SQLite::SQLite3)
target_include_directories(vpbench_tests PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
target_compile_definitions(vpbench_tests PRIVATE
  VPBENCH_SHARED_DATA="${VPBENCH_SHARED_DATA}" VPBENCH_BINARY="$<TARGET_FILE:vpbench>"
  VPBENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(vpbench_tests vpbench)
include(GoogleTest)
gtest_discover_tests(vpbench_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
