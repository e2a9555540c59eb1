// Embedded procedural scenes: vpbench's own default inputs, deterministic from
// their parameters (no shipped third-party meshes). Sized like the paper's
// objects (thousands to ~100k triangles) and scaled by `detail`.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace vp {

struct SceneParams {
  double detail = 1.0;     // resolution multiplier: triangle count grows ~ detail^2
  std::uint64_t seed = 1;  // for the scenes with random parts (terrain, city)
};

struct SceneInfo {
  std::string name;
  std::string description;
  std::string default_views;  // the candidate-view generator that suits it
};

const std::vector<SceneInfo>& scene_catalogue();
bool is_scene(const std::string& name);
// Throws InputError for an unknown name or a detail outside (0, 16].
TriMesh make_scene(const std::string& name, const SceneParams& params = {});

}  // namespace vp
