# vpcore: the data flow up to the instance (mesh -> views -> visibility ->
# instance) plus solutions and verification. See docs/architecture.md for what
# each folder may depend on.
add_library(vpcore STATIC
  core/error.cpp core/io.cpp core/lock.cpp core/process.cpp core/memory.cpp core/status_line.cpp core/json.cpp core/text_reader.cpp
  mesh/mesh.cpp mesh/mesh_io.cpp mesh/scenes.cpp
  views/views.cpp
  visibility/ray_scene.cpp visibility/extract.cpp visibility/build.cpp
  instance/instance.cpp instance/formats.cpp instance/binary.cpp
  solution/solution.cpp solution/verify.cpp
  report/render.cpp report/annotate.cpp
)
target_include_directories(vpcore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vpcore
  PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE embree assimp::assimp TBB::tbb ZLIB::ZLIB)
target_include_directories(vpcore SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_compile_options(vpcore PRIVATE ${VPBENCH_WARNINGS})
