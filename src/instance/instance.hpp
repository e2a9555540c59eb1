// The set-cover instance: the hand-off point of the data flow. Everything
// before it (mesh, views, Embree) produces one; everything after it (solvers,
// verification, reports) reads only this.
//
//   U = faces (elements), weight a_i = face area (1 for OR-Library rows)
//   S_j = faces seen by view j (sets), cost c_j (1 = the paper's case)
//   min sum_j c_j x_j  s.t.  sum_i a_i [i covered] >= rcc * A_coverable
//
// Both directions are stored in CSR form (view -> faces is the master copy,
// face -> views is its transpose), plus face adjacency (unique edges with
// lengths and adjacent faces) for the boundary length of Kaba eq. 3-4.
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/ids.hpp"
#include "mesh/mesh.hpp"
#include "views/views.hpp"

namespace vp {

class Instance {
 public:
  std::string name;
  // Provenance: ordered key/value pairs (mesh path and hash, generators, camera...).
  std::vector<std::pair<std::string, std::string>> meta;

  // --- set cover (what solvers read) ---
  std::vector<double> view_cost;             // c_j, by ViewId; 8 bytes per view
  std::vector<double> face_weight;           // a_i, by FaceId; 8 bytes per face
  std::vector<std::int64_t> set_offsets{0};  // CSR view -> faces; 8 bytes per view
  std::vector<FaceId> set_faces;             // sorted within a view; 4 bytes per nonzero

  // --- adjacency (optional; empty for OR-Library instances) ---
  std::vector<double> edge_length;
  std::vector<std::int64_t> edge_offsets{0};  // CSR edge -> adjacent faces
  std::vector<FaceId> edge_faces;

  // --- geometry (optional: poses, camera, mesh for rendering and tours) ---
  std::vector<View> views;  // empty, or one per view
  std::optional<Camera> camera;
  TriMesh mesh;  // empty, or triangles = faces in FaceId order

  std::size_t num_views() const { return view_cost.size(); }
  std::size_t num_faces() const { return face_weight.size(); }
  std::size_t nnz() const { return set_faces.size(); }
  std::size_t num_edges() const { return edge_length.size(); }
  bool has_geometry() const { return !views.empty(); }
  bool has_mesh() const { return !mesh.triangles.empty(); }

  std::span<const FaceId> faces_of(ViewId v) const {
    return {set_faces.data() + set_offsets[v.index()], set_faces.data() + set_offsets[v.index() + 1]};
  }
  std::span<const ViewId> views_of(FaceId f) const {
    return {face_views_.data() + face_offsets_[f.index()], face_views_.data() + face_offsets_[f.index() + 1]};
  }
  std::span<const FaceId> faces_of_edge(EdgeId e) const {
    return {edge_faces.data() + edge_offsets[e.index()], edge_faces.data() + edge_offsets[e.index() + 1]};
  }
  // Edges around a face (built by finalize when adjacency exists).
  std::span<const EdgeId> edges_of(FaceId f) const {
    return {face_edges_.data() + face_edge_offsets_[f.index()], face_edges_.data() + face_edge_offsets_[f.index() + 1]};
  }
  // The same two lists with 16-bit ids where every id fits (at most 65 536
  // faces for faces_of, 65 536 views for views_of): fn is called with a
  // std::span<const std::uint16_t>, or else with the span above, so it is
  // written once as a generic lambda reading ids through index_of. Greedy's
  // passes over the nonzeros are bound by memory traffic once the lists
  // outgrow the caches, and these copies halve it (docs/performance.md).
  template <class Fn>
  decltype(auto) visit_faces_of(ViewId v, Fn&& fn) const {
    if (short_faces_)
      return fn(std::span<const std::uint16_t>(short_set_faces_.data() + set_offsets[v.index()],
                                               short_set_faces_.data() + set_offsets[v.index() + 1]));
    return fn(faces_of(v));
  }
  template <class Fn>
  decltype(auto) visit_views_of(FaceId f, Fn&& fn) const {
    if (short_views_)
      return fn(std::span<const std::uint16_t>(short_face_views_.data() + face_offsets_[f.index()],
                                               short_face_views_.data() + face_offsets_[f.index() + 1]));
    return fn(views_of(f));
  }
  bool coverable(FaceId f) const { return face_offsets_[f.index() + 1] > face_offsets_[f.index()]; }
  double total_weight() const { return total_weight_; }
  double coverable_weight() const { return coverable_weight_; }
  std::size_t num_coverable() const { return num_coverable_; }

  // Checks every invariant (ids in range, sorted unique sets, finite positive
  // weights and costs, sizes of optional parts), builds the transposes and
  // totals and, beside them on a second thread, the fingerprint. Throws
  // InputError(source, ...) on a violation. An instance changed after
  // finalize must be finalized again.
  void finalize(const std::string& source = "");

  // Identity of the optimisation problem: 64-bit FNV-1a over counts, costs,
  // weights, sets and adjacency (docs/formats.md). Geometry and names are
  // excluded: they do not change which solutions are valid. The one
  // finalize computed (computed here for an instance never finalized).
  std::string fingerprint() const;

  std::string meta_value(const std::string& key) const;

 private:
  void validate(const std::string& source) const;
  void build_derived(const std::string& source);
  void transpose_sets();
  std::string compute_fingerprint() const;

  std::string fingerprint_;  // set by finalize

  std::vector<std::int64_t> face_offsets_;
  std::vector<ViewId> face_views_;
  bool short_faces_ = false, short_views_ = false;
  std::vector<std::uint16_t> short_set_faces_, short_face_views_;  // empty unless the flag is set
  std::vector<std::int64_t> face_edge_offsets_;
  std::vector<EdgeId> face_edges_;
  double total_weight_ = 0, coverable_weight_ = 0;
  std::size_t num_coverable_ = 0;
};

}  // namespace vp
