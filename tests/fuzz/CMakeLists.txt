# libFuzzer targets (clang only): configured by tests/fuzz/run.sh with
# -DVPBENCH_FUZZ=ON, which also instruments every vpbench library.
set(VPBENCH_FUZZ_TARGETS vpi orlib_scp orlib_rail solution view_csv view_json rl_model campaign bal records tour vpb)
set(id 1)
foreach(name ${VPBENCH_FUZZ_TARGETS})
  add_executable(fuzz_${name} fuzz_targets.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE VPBENCH_FUZZ_TARGET=${id})
  target_link_libraries(fuzz_${name} PRIVATE vpexplore vpcampaign vprender)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  math(EXPR id "${id} + 1")
endforeach()
