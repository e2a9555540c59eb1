# One library a stage of the data flow up to the instance (mesh -> views ->
# visibility -> instance), plus solutions and verification and the coverage
# renders. Each links only what its row of docs/architecture.md allows, the
# third-party libraries PRIVATE (Embree only in vpvisibility, assimp only in
# vpmesh); tests/test_architecture.cpp checks the includes against the same
# table. All share the include root src/.
add_library(vpcore STATIC
  core/error.cpp core/io.cpp core/lock.cpp core/process.cpp core/memory.cpp core/status_line.cpp core/json.cpp
  core/text_reader.cpp)
target_link_libraries(vpcore PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB)

add_library(vpmesh STATIC mesh/mesh.cpp mesh/mesh_io.cpp mesh/scenes.cpp)
target_link_libraries(vpmesh PUBLIC vpcore PRIVATE assimp::assimp)

add_library(vpviews STATIC views/views.cpp)
target_link_libraries(vpviews PUBLIC vpmesh)

# The instance holds its mesh and views as data (types only: boundary
# lengths, renders and tours read them); nothing of assimp or Embree.
add_library(vpinstance STATIC instance/instance.cpp instance/formats.cpp instance/binary.cpp)
target_link_libraries(vpinstance PUBLIC vpviews PRIVATE TBB::tbb ZLIB::ZLIB)

add_library(vpsolution STATIC solution/solution.cpp solution/verify.cpp)
target_link_libraries(vpsolution PUBLIC vpinstance)

add_library(vpvisibility STATIC visibility/ray_scene.cpp visibility/extract.cpp visibility/build.cpp)
target_link_libraries(vpvisibility PUBLIC vpinstance PRIVATE embree TBB::tbb)

add_library(vprender STATIC report/render.cpp report/annotate.cpp)
target_link_libraries(vprender PUBLIC vpsolution PRIVATE vpvisibility)
target_include_directories(vprender SYSTEM PRIVATE ${STB_INCLUDE_DIR})

foreach(stage vpcore vpmesh vpviews vpinstance vpsolution vpvisibility vprender)
  target_include_directories(${stage} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${stage} PRIVATE ${VPBENCH_WARNINGS})
endforeach()
