// The extraction stage as one call, from a declarative spec: an embedded scene
// or a mesh file, candidate views, camera and sampling settings -> instance.
// Used by `vpbench extract` and by campaigns (which cache its output by the
// spec's content hash), so both produce byte-identical instances.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "instance/instance.hpp"
#include "mesh/mesh.hpp"
#include "visibility/extract.hpp"

namespace vp {

struct ExtractSpec {
  std::string mesh;  // mesh file, or empty with `scene` set
  std::string scene;
  double detail = 1.0;
  std::uint64_t scene_seed = 1;
  std::string views;   // generator spec; empty = the scene's default, else sphere:300
  std::string up;      // up axis added to the generator (with_up_axis); empty = the generator's own
  std::string camera;  // parse_camera text; empty = defaults
  ExtractOptions options;
  std::string name;  // instance name; empty = scene name / mesh file stem
  // Shard `shard` of `shards`: only the candidate views [shard*N/shards,
  // (shard+1)*N/shards) of the N generated; join_shards puts the parts back
  // together into the instance one run writes.
  std::size_t shard = 0, shards = 1;
};

struct BuildReport {
  MeshReport mesh;
  ExtractStats extract;
  std::size_t mesh_faces = 0;
  std::size_t candidate_views = 0;
  std::string views_spec;  // the generator actually used
};

// Hash of everything the instance depends on: the spec's settings and the
// mesh file's bytes (not its path), so a moved file still hits the cache.
std::string spec_hash(const ExtractSpec& spec);

Instance build_instance(const ExtractSpec& spec, BuildReport* report = nullptr, const ExtractHooks& hooks = {});

// "I/N" with 0 <= I < N -> {I, N}; InputError naming `what` otherwise.
std::pair<std::size_t, std::size_t> parse_shard(const std::string& text, const std::string& what);

// The instance a single extraction writes, from every shard of it (in any
// order): the views and their sets in candidate order, everything else from
// the first part. InputError naming the part when one is missing, repeated,
// from another extraction or not a shard.
Instance join_shards(std::vector<Instance> parts, const std::vector<std::string>& names);

}  // namespace vp
