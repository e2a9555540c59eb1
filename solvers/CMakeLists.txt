# vpsolvers: solver framework and solver families. Depends on the instance,
# solution and verification stages only (never on visibility or Embree;
# tests/test_architecture.cpp checks the includes).
add_library(vpsolvers STATIC
  framework.cpp run_spec.cpp registry.cpp bounds.cpp cover_model.cpp exact.cpp partial_bnb.cpp coverage.cpp quantize.cpp reduce.cpp boundary.cpp thread_sums.cpp
  child.cpp components.cpp greedy.cpp lambda_greedy.cpp ilp_cbc.cpp lp_ipopt.cpp lagrangian.cpp local_search.cpp annealing.cpp
  rl/network.cpp rl/environment.cpp rl/agents.cpp
)
target_include_directories(vpsolvers PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(vpsolvers PUBLIC vpsolution PRIVATE PkgConfig::CBC vpbench_cadical PkgConfig::IPOPT vpbench_suitesparse TBB::tbb)
target_compile_options(vpsolvers PRIVATE ${VPBENCH_WARNINGS})
# The sanitizer build also checks BoundaryCover's state after every operation
# on small instances (solvers/boundary.hpp, check).
if(VPBENCH_SANITIZE)
  target_compile_definitions(vpsolvers PRIVATE VPBENCH_CHECK_STATE)
endif()
