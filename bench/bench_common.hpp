// The instances the solver and RL benchmarks share, 300 sphere views and the
// default camera, extracted once: the embedded knot (25 600 faces), and a real
// mesh of ~50k faces (the shared bunny, 69 451 faces, when present; else the
// knot at detail 1.4, saying so).
#pragma once
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "mesh/mesh.hpp"
#include "mesh/scenes.hpp"
#include "visibility/extract.hpp"

namespace vp::bench {

inline Instance extract_300(const TriMesh& m, const std::string& name) {
  Camera c;
  c.near = -1;
  resolve_camera_limits(c, m.bounds());
  Instance inst = extract_instance(m, generate_views("sphere:300", m), c, {});
  inst.name = name;
  return inst;
}

inline const Instance& knot_instance() {
  static std::unique_ptr<Instance> inst;
  if (!inst) inst = std::make_unique<Instance>(extract_300(make_scene("knot"), "knot"));
  return *inst;
}

#ifdef VPBENCH_SHARED_DATA
inline const Instance& mesh_instance() {
  static std::unique_ptr<Instance> inst;
  if (!inst) {
    const std::string bunny = std::string(VPBENCH_SHARED_DATA) + "/meshes/bunny.obj";
    if (std::filesystem::exists(bunny)) {
      inst = std::make_unique<Instance>(extract_300(load_mesh(bunny), "bunny"));
    } else {
      std::fprintf(stderr, "bench: %s absent, using the knot at detail 1.4 as the ~50k-face mesh\n", bunny.c_str());
      inst = std::make_unique<Instance>(extract_300(make_scene("knot", {1.4, 1}), "knot-detail1.4"));
    }
  }
  return *inst;
}
#endif

}  // namespace vp::bench
