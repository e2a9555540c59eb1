// Point clouds for online exploration (Tamassia et al. §V-A): BAL
// structure-from-motion reconstructions (../shared/data/bal/NOTES.md), PLY
// point clouds, or points sampled on a mesh (the embedded `city` scene, the
// default), then floor alignment by PCA, sparse-point filtering on the voxel
// grid, re-alignment, percentile clipping, and per-point visibility normals.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "mesh/mesh.hpp"

namespace vp {

struct PointCloud {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;                         // unit, or zero: visible from every direction (as in the paper)
  std::vector<std::vector<std::int32_t>> observers;  // BAL: the cameras that observed each point
  std::vector<Vec3> cameras;                         // BAL camera centres c = -R^T t
  std::vector<Vec3> camera_up;                       // BAL camera up R^T e_y
  std::string source;
};

// BAL text: <ncam> <npts> <nobs>, observations, 9 numbers a camera, 3 a point;
// tokens may span lines (blank lines allowed). InputError with file and line.
PointCloud read_bal(const std::string& path);
PointCloud parse_bal(const std::string& text, const std::string& source);
// A PLY (or any assimp-readable) file's vertices, with its normals when present.
PointCloud read_point_file(const std::string& path);
// Area-uniform samples on a mesh, `density` points per unit area, with the
// faces' normals (seeded).
PointCloud sample_mesh_points(const TriMesh& mesh, double density, std::uint64_t seed, const std::string& source);

struct PrepareOptions {
  bool align = true;             // PCA floor alignment (point files; meshes are already z-up)
  double clip_percent = 1.0;     // keep the [p, 100 - p] percentile box per axis
  double voxel = 4.0;            // grid of the sparse filter (scene units)
  int min_points_per_voxel = 2;  // points in sparser voxels are dropped
  bool estimate_normals = true;  // local PCA where no normal is given
  double normal_radius = 0;      // neighbourhood radius; 0 = voxel / 2
};

struct PrepareReport {
  std::size_t input = 0, clipped = 0, sparse_dropped = 0, kept = 0;
  std::size_t normals_estimated = 0, normals_unreliable = 0;
  bool flipped_up = false;
};

// The §V-A pipeline; afterwards z is the elevation and the two dominant axes
// span the floor.
PrepareReport prepare_cloud(PointCloud& cloud, const PrepareOptions& opt);

// Rotates the cloud (and cameras) so the smallest-variance PCA axis is z.
// The sign: against the cameras' mean up when there are cameras, else so that
// the lowest tenth of the elevation range holds more points than the highest
// (the "relevant set of points at the basement" the paper relies on).
bool align_floor_pca(PointCloud& cloud);

}  // namespace vp
