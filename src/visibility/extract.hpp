// Visibility extraction: which faces each candidate view sees under the camera
// model (Tamassia eq. 1-5: FOV pyramid, far = resolution limit, near = focus
// limit, angle of incidence) with exact occlusion by the mesh itself (Embree).
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "instance/instance.hpp"
#include "mesh/mesh.hpp"
#include "views/views.hpp"
#include "visibility/ray_scene.hpp"

namespace vp {

enum class SamplingMode {
  Faces,   // a face is seen when >= min_fraction of its sample points pass all tests
  Pixels,  // Kaba's virtual RGB camera: one ray per pixel, a face needs >= min_hits rays
};

struct ExtractOptions {
  SamplingMode mode = SamplingMode::Faces;
  int samples = 1;            // sample points per face (faces mode): 1 = centroid, up to 7
  double min_fraction = 0.5;  // of the samples that must be seen (faces mode)
  int min_hits = 1;           // pixel rays needed (pixels mode)
  double min_clearance = -1;  // views closer than this to the surface are dropped; <0: camera near
  int threads = 0;            // 0 = all cores; the output does not depend on it
  bool drop_inside = true;    // drop views inside a closed mesh's solid
  // Faces mode: Single casts a view's rays as Embree's stream of single
  // rays; Packet sorts them by image tile and traces them 16 at a time. Both
  // give the same instance (a test); Single is the default because packets
  // were slower on every mesh measured (docs/performance.md, "Extraction").
  RayScene::Cast cast = RayScene::Cast::Single;
  bool allow_no_views = false;  // a shard of the candidates may keep none
};

struct ExtractStats {
  std::size_t views_in = 0;
  std::size_t dropped_inside = 0;
  std::size_t dropped_close = 0;
  std::size_t rays = 0;  // occlusion (faces) or primary (pixels) rays cast
  double seconds = 0;
};

// The peak memory of an extraction, estimated before most of it is done:
// the nonzeros from a sample of the views, the bytes from the process's
// resident memory at that point plus what the instance and its file will
// add (docs/performance.md, "Extraction memory" has the model and its error).
struct ExtractEstimate {
  std::size_t views = 0;
  std::size_t sampled_views = 0;
  double nonzeros = 0;
  double resident_bytes = 0;  // when the estimate was made
  double peak_bytes = 0;
};

// What extract_instance reports while it runs; every part is optional.
struct ExtractHooks {
  std::string source;                   // names the mesh or scene in a memory refusal
  double output_bytes_per_nonzero = 0;  // the encoded file held in memory while it is written
  // Once, after the sampled views and the memory admission, before the rest.
  std::function<void(const ExtractEstimate&)> estimate;
  // After each view, from worker threads: must be thread-safe and cheap.
  std::function<void(std::size_t done, std::size_t total)> progress;
};

// Faces seen by each view (sorted ids), the core of extraction.
std::vector<std::vector<FaceId>> visible_faces(const RayScene& scene, const std::vector<View>& views, const Camera& cam,
                                               const ExtractOptions& opt, std::size_t* rays_cast = nullptr);

// Drops views inside the solid or too close to the surface, counting them.
std::vector<View> filter_views(const RayScene& scene, const std::vector<View>& views, double min_clearance,
                               bool drop_inside, ExtractStats& stats);

// The whole stage: mesh + views + camera -> instance (weights = areas,
// adjacency = mesh edges, geometry and mesh embedded).
// Refuses, with InputError, when the estimate exceeds the memory limit
// (core/memory.hpp).
Instance extract_instance(const TriMesh& mesh, const std::vector<View>& views, const Camera& cam,
                          const ExtractOptions& opt, ExtractStats* stats = nullptr, const ExtractHooks& hooks = {});

std::string to_string(SamplingMode m);
SamplingMode parse_sampling_mode(const std::string& s);

}  // namespace vp
