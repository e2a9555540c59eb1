# Every third-party library vpbench uses, found once here from Debian's packages.
# docs/dependencies.md says what each is for; ../shared/design/DEPENDENCIES.md
# lists the traps worked around below.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED CONFIG)
find_package(assimp 5.2 REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(ZLIB REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(GTest REQUIRED CONFIG)
find_package(benchmark REQUIRED CONFIG)
if(NOT NLopt_DIR)
  set(NLopt_DIR /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx)
endif()
find_package(NLopt REQUIRED CONFIG)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc osi-clp)

# OMPL: its config has no target and pkg-config ompl is broken; libompl.so alone links.
find_package(ompl REQUIRED)
list(GET OMPL_LIBRARIES 0 VPBENCH_OMPL_LIB)
add_library(vpbench_ompl INTERFACE)
target_include_directories(vpbench_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(vpbench_ompl INTERFACE ${VPBENCH_OMPL_LIB})

# SuiteSparse ships neither a CMake config nor a .pc file on Debian 12.
find_path(SUITESPARSE_INCLUDE_DIR cs.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CXSPARSE_LIB cxsparse REQUIRED)
find_library(SUITESPARSECONFIG_LIB suitesparseconfig REQUIRED)
add_library(vpbench_suitesparse INTERFACE)
target_include_directories(vpbench_suitesparse SYSTEM INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(vpbench_suitesparse INTERFACE ${CXSPARSE_LIB} ${SUITESPARSECONFIG_LIB})

# stb is header-only (stb_image_write for PNG output).
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)

# CaDiCaL (Debian's libcadical-dev: a static library and one header, no
# CMake config or .pc file): the SAT oracle of the exact solver.
find_path(CADICAL_INCLUDE_DIR cadical.hpp REQUIRED)
find_library(CADICAL_LIB NAMES libcadical.a cadical REQUIRED)
add_library(vpbench_cadical INTERFACE)
target_include_directories(vpbench_cadical SYSTEM INTERFACE ${CADICAL_INCLUDE_DIR})
target_link_libraries(vpbench_cadical INTERFACE ${CADICAL_LIB})
