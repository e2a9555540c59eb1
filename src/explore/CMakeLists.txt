# vpexplore: online exploration with the directional descriptor (Tamassia et
# al.): point clouds, descriptor, strategies, NLopt tuning. Paths come from
# vptours (OMPL on the navigation map).
add_library(vpexplore STATIC pointcloud.cpp descriptor.cpp explorer.cpp offline.cpp tune.cpp)
target_include_directories(vpexplore PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(vpexplore PUBLIC vptours vpsolvers PRIVATE vprender assimp::assimp NLopt::nlopt_cxx)
target_compile_options(vpexplore PRIVATE ${VPBENCH_WARNINGS})
