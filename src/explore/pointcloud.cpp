#include "explore/pointcloud.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <unordered_map>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/text_reader.hpp"

namespace vp {

PointCloud parse_bal(const std::string& text, const std::string& source) {
  TextReader in(text, source);
  PointCloud pc;
  pc.source = source;
  const auto ncam = in.integer("camera count", 0, 10'000'000);
  const auto npts = in.integer("point count", 0, 100'000'000);
  const auto nobs = in.integer("observation count", 0, 1'000'000'000);
  // 4 tokens an observation, 9 a camera, 3 a point: refuse counts the file cannot hold before allocating.
  if (static_cast<double>(4 * nobs + 9 * ncam + 3 * npts) > static_cast<double>(text.size()))
    in.fail(fmt::format("the counts ({} cameras, {} points, {} observations) need more tokens than the file has", ncam,
                        npts, nobs));
  pc.observers.assign(static_cast<std::size_t>(npts), {});
  for (std::int64_t k = 0; k < nobs; ++k) {
    auto c = in.integer("camera index", 0, ncam - 1);
    auto p = in.integer("point index", 0, npts - 1);
    in.real("observation x");
    in.real("observation y");
    auto& obs = pc.observers[static_cast<std::size_t>(p)];
    if (obs.empty() || obs.back() != c) obs.push_back(static_cast<std::int32_t>(c));
  }
  for (std::int64_t k = 0; k < ncam; ++k) {
    Vec3 r, t;
    for (int i = 0; i < 3; ++i) r[i] = in.real("camera rotation");
    for (int i = 0; i < 3; ++i) t[i] = in.real("camera translation");
    in.real("focal length");
    in.real("k1");
    in.real("k2");
    // R = exp([r]x) (Rodrigues); centre c = -R^T t, up = R^T e_y (NOTES.md).
    double theta = r.norm();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (theta > 1e-12) R = Eigen::AngleAxisd(theta, r / theta).toRotationMatrix();
    pc.cameras.push_back(-R.transpose() * t);
    pc.camera_up.push_back(R.transpose() * Vec3::UnitY());
  }
  pc.points.reserve(static_cast<std::size_t>(npts));
  for (std::int64_t k = 0; k < npts; ++k) {
    Vec3 p;
    for (int i = 0; i < 3; ++i) p[i] = in.real("point coordinate");
    pc.points.push_back(p);
  }
  if (!in.at_end()) in.fail("unexpected tokens after the last point");
  pc.normals.assign(pc.points.size(), Vec3::Zero());
  return pc;
}

PointCloud read_bal(const std::string& path) { return parse_bal(read_file(path), path); }

PointCloud read_point_file(const std::string& path) {
  precheck_for_assimp(path);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  if (!scene) throw InputError(path, "", std::string("cannot read points: ") + importer.GetErrorString());
  PointCloud pc;
  pc.source = path;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      Vec3 p(mesh->mVertices[v].x, mesh->mVertices[v].y, mesh->mVertices[v].z);
      if (!p.allFinite()) throw InputError(path, fmt::format("vertex {}", v), "non-finite coordinate");
      pc.points.push_back(p);
      Vec3 n = Vec3::Zero();
      if (mesh->HasNormals()) {
        n = Vec3(mesh->mNormals[v].x, mesh->mNormals[v].y, mesh->mNormals[v].z);
        n = n.allFinite() && n.norm() > 1e-12 ? Vec3(n.normalized()) : Vec3(Vec3::Zero());
      }
      pc.normals.push_back(n);
    }
  }
  if (pc.points.empty()) throw InputError(path, "", "holds no points");
  pc.observers.assign(pc.points.size(), {});
  return pc;
}

PointCloud sample_mesh_points(const TriMesh& mesh, double density, std::uint64_t seed, const std::string& source) {
  PointCloud pc;
  pc.source = source;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Vec3& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Vec3& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    Vec3 cr = (b - a).cross(c - a);
    double area = 0.5 * cr.norm();
    if (area <= 0) continue;
    // The expected count is density x area; the fraction is drawn.
    double want = density * area;
    auto n = static_cast<std::size_t>(want);
    if (u(rng) < want - static_cast<double>(n)) ++n;
    for (std::size_t k = 0; k < n; ++k) {
      double r1 = std::sqrt(u(rng)), r2 = u(rng);
      pc.points.push_back((1 - r1) * a + r1 * (1 - r2) * b + r1 * r2 * c);
      pc.normals.push_back(cr.normalized());
    }
  }
  pc.observers.assign(pc.points.size(), {});
  return pc;
}

namespace {

Eigen::Matrix3d principal_axes(const std::vector<Vec3>& pts, Vec3& mean) {
  mean = Vec3::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(std::max<std::size_t>(pts.size(), 1));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  return es.eigenvectors();  // columns by increasing eigenvalue
}

void transform(PointCloud& pc, const Eigen::Matrix3d& R, const Vec3& centre) {
  for (auto& p : pc.points) p = R * (p - centre);
  for (auto& n : pc.normals) n = R * n;
  for (auto& c : pc.cameras) c = R * (c - centre);
  for (auto& u : pc.camera_up) u = R * u;
}

template <typename Keep>
void keep_points(PointCloud& pc, Keep keep) {
  std::size_t w = 0;
  for (std::size_t i = 0; i < pc.points.size(); ++i) {
    if (!keep(i)) continue;
    pc.points[w] = pc.points[i];
    pc.normals[w] = pc.normals[i];
    pc.observers[w] = std::move(pc.observers[i]);
    ++w;
  }
  pc.points.resize(w);
  pc.normals.resize(w);
  pc.observers.resize(w);
}

// A voxel's integer coordinates (std::array supplies the equality the maps
// need) and its spatial hash, passed to the maps as a function pointer.
using CellKey = std::array<std::int64_t, 3>;
std::size_t cell_hash(const CellKey& k) {
  return static_cast<std::size_t>(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL);
}
using CellHash = decltype(&cell_hash);
CellKey cell_of(const Vec3& p, double size) {
  return {static_cast<std::int64_t>(std::floor(p.x() / size)), static_cast<std::int64_t>(std::floor(p.y() / size)),
          static_cast<std::int64_t>(std::floor(p.z() / size))};
}

}  // namespace

bool align_floor_pca(PointCloud& pc) {
  if (pc.points.size() < 3) return false;
  Vec3 mean;
  Eigen::Matrix3d ax = principal_axes(pc.points, mean);
  // The two dominant axes span the floor; the third is the elevation.
  Vec3 e1 = ax.col(2), e2 = ax.col(1), e3 = ax.col(0);
  bool flip = false;
  if (!pc.camera_up.empty()) {
    Vec3 up = Vec3::Zero();
    for (const auto& u : pc.camera_up) up += u;
    flip = up.dot(e3) < 0;
  } else {
    double lo = 1e300, hi = -1e300;
    for (const auto& p : pc.points) {
      double z = (p - mean).dot(e3);
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
    std::size_t bottom = 0, top = 0;
    for (const auto& p : pc.points) {
      double z = (p - mean).dot(e3);
      if (z < lo + 0.1 * (hi - lo)) ++bottom;
      if (z > hi - 0.1 * (hi - lo)) ++top;
    }
    flip = top > bottom;
  }
  if (flip) {
    e3 = -e3;
    e2 = -e2;  // keeps the frame right-handed
  }
  if (e1.cross(e2).dot(e3) < 0) e2 = -e2;
  Eigen::Matrix3d R;
  R.row(0) = e1.transpose();
  R.row(1) = e2.transpose();
  R.row(2) = e3.transpose();
  transform(pc, R, mean);
  return flip;
}

PrepareReport prepare_cloud(PointCloud& pc, const PrepareOptions& opt) {
  PrepareReport rep;
  rep.input = pc.points.size();
  if (pc.normals.size() != pc.points.size()) pc.normals.assign(pc.points.size(), Vec3::Zero());
  if (pc.observers.size() != pc.points.size()) pc.observers.assign(pc.points.size(), {});
  if (opt.align) rep.flipped_up = align_floor_pca(pc);
  // Percentile clipping per axis (SfM outliers make the raw box 3-20x the 1-99 % box).
  if (opt.clip_percent > 0 && pc.points.size() > 10) {
    Vec3 lo, hi;
    for (int a = 0; a < 3; ++a) {
      std::vector<double> v;
      v.reserve(pc.points.size());
      for (const auto& p : pc.points) v.push_back(p[a]);
      auto at = [&](double q) {
        auto k = static_cast<std::size_t>(std::clamp(q / 100.0, 0.0, 1.0) * static_cast<double>(v.size() - 1));
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
        return v[k];
      };
      lo[a] = at(opt.clip_percent);
      hi[a] = at(100.0 - opt.clip_percent);
    }
    std::size_t before = pc.points.size();
    keep_points(pc, [&](std::size_t i) {
      const Vec3& p = pc.points[i];
      return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
    });
    rep.clipped = before - pc.points.size();
  }
  // Sparse filter: points in voxels holding fewer than the threshold go.
  if (opt.min_points_per_voxel > 1) {
    std::unordered_map<CellKey, int, CellHash> count(0, &cell_hash);
    for (const auto& p : pc.points) count[cell_of(p, opt.voxel)]++;
    std::size_t before = pc.points.size();
    keep_points(pc, [&](std::size_t i) { return count[cell_of(pc.points[i], opt.voxel)] >= opt.min_points_per_voxel; });
    rep.sparse_dropped = before - pc.points.size();
  }
  // Re-alignment without the gross outliers (§V-A).
  if (opt.align) align_floor_pca(pc);
  rep.kept = pc.points.size();
  if (opt.estimate_normals) {
    const double r = opt.normal_radius > 0 ? opt.normal_radius : 0.5 * opt.voxel;
    std::unordered_map<CellKey, std::vector<std::size_t>, CellHash> grid(0, &cell_hash);
    for (std::size_t i = 0; i < pc.points.size(); ++i) grid[cell_of(pc.points[i], r)].push_back(i);
    Vec3 centroid = Vec3::Zero();
    for (const auto& p : pc.points) centroid += p;
    centroid /= static_cast<double>(std::max<std::size_t>(pc.points.size(), 1));
    for (std::size_t i = 0; i < pc.points.size(); ++i) {
      if (pc.normals[i].squaredNorm() > 0) continue;  // given (mesh samples, PLY normals)
      const Vec3& p = pc.points[i];
      CellKey c = cell_of(p, r);
      std::vector<Vec3> nb;
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            auto it = grid.find(CellKey{c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == grid.end()) continue;
            for (std::size_t j : it->second)
              if ((pc.points[j] - p).squaredNorm() <= r * r) nb.push_back(pc.points[j]);
          }
      // Local PCA (the paper's semi-automatic labelling, automated): the
      // normal is the least-variance axis of a locally planar neighbourhood;
      // elsewhere the point stays visible from every direction.
      if (nb.size() < 6) {
        ++rep.normals_unreliable;
        continue;
      }
      Vec3 m;
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      m = Vec3::Zero();
      for (const auto& q : nb) m += q;
      m /= static_cast<double>(nb.size());
      for (const auto& q : nb) cov += (q - m) * (q - m).transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
      Eigen::Vector3d ev = es.eigenvalues();
      double variation = ev[0] / std::max(ev.sum(), 1e-300);
      if (variation > 0.05) {
        ++rep.normals_unreliable;
        continue;
      }
      Vec3 n = es.eigenvectors().col(0);
      // Oriented towards the cameras that saw the point; without cameras,
      // towards the cloud's vertical axis through its centroid (the open space
      // a square's facades face).
      Vec3 towards = Vec3::Zero();
      for (auto cam : pc.observers[i])
        if (static_cast<std::size_t>(cam) < pc.cameras.size()) towards += pc.cameras[static_cast<std::size_t>(cam)] - p;
      if (towards.squaredNorm() == 0) towards = Vec3(centroid.x() - p.x(), centroid.y() - p.y(), 0);
      if (n.dot(towards) < 0) n = -n;
      pc.normals[i] = n;
      ++rep.normals_estimated;
    }
  }
  return rep;
}

}  // namespace vp
