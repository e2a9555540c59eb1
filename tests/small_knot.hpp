// A small instance built by Embree for the integration tests: the embedded
// knot at detail 0.4, near and far from the mesh's size.
#pragma once
#include <string>

#include "mesh/scenes.hpp"
#include "views/views.hpp"
#include "visibility/extract.hpp"

namespace vp::test {

// `views`: a candidate-view spec, e.g. "sphere:40".
inline Instance small_knot(const std::string& views) {
  TriMesh knot = make_scene("knot", {0.4, 1});
  Camera c;
  c.near = -1;
  resolve_camera_limits(c, knot.bounds());
  return extract_instance(knot, generate_views(views, knot), c, {});
}

}  // namespace vp::test
