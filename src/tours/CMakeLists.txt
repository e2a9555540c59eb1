# vptours: tours after selection (OMPL paths, visit order, coverage versus
# distance). OMPL is included by planner.cpp only.
add_library(vptours STATIC nav_map.cpp order.cpp planner.cpp tour.cpp)
target_include_directories(vptours PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(vptours PUBLIC vpsolution vpvisibility PRIVATE vpbench_ompl)
target_compile_options(vptours PRIVATE ${VPBENCH_WARNINGS})
