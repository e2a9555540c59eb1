// The instance the solver and RL benchmarks share: the embedded knot (25 600
// faces) with 300 sphere views and the default camera, extracted once.
#pragma once
#include <memory>

#include "mesh/scenes.hpp"
#include "visibility/extract.hpp"

namespace vp::bench {

inline const Instance& knot_instance() {
  static std::unique_ptr<Instance> inst;
  if (!inst) {
    TriMesh m = make_scene("knot");
    Camera c;
    c.near = -1;
    resolve_camera_limits(c, m.bounds());
    inst = std::make_unique<Instance>(extract_instance(m, generate_views("sphere:300", m), c, {}));
  }
  return *inst;
}

}  // namespace vp::bench
