#include "explore/explorer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <set>

#include "core/error.hpp"
#include "core/names.hpp"
#include "report/annotate.hpp"
#include "report/render.hpp"
#include "tours/planner.hpp"

namespace vp {

using nlohmann::json;

namespace {
double rad(double d) { return d * std::numbers::pi / 180.0; }
}  // namespace

namespace {
constexpr NameTable<Strategy, 5> kStrategyNames{{{Strategy::Coordinated, "coordinated"},
                                                 {Strategy::Uncoordinated, "uncoordinated"},
                                                 {Strategy::Random, "random"},
                                                 {Strategy::SemiRandom, "semi-random"},
                                                 {Strategy::Offline, "offline"}}};
}  // namespace

Strategy parse_strategy(const std::string& s) {
  if (const auto st = value_of(kStrategyNames, s)) return *st;
  throw InputError("", "--strategy", "\"" + s + "\" is not " + names_of(kStrategyNames, ", ") + " or all");
}

std::string to_string(Strategy s) { return name_of(kStrategyNames, s); }

ExploreScene::ExploreScene(PointCloud pc, const PrepareReport& rep, const ExploreSettings& s, const TriMesh* mesh)
    : cloud(std::move(pc)), prepared(rep), source(cloud.source) {
  if (cloud.points.empty()) throw InputError(source, "", "no points left after preparation");
  const double u = s.metres_per_unit;
  std::vector<double> z;
  for (const auto& p : cloud.points) z.push_back(p.z());
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 50), z.end());
  floor = z[z.size() / 50];  // the 2nd percentile: the ground the robots drive on
  camera = s.camera;
  camera.near = s.camera.near / u;
  camera.far = s.camera.far / u;
  sensed = std::make_unique<SensedScene>(cloud.points, cloud.normals, s.voxel_m / u, camera);
  Aabb box;
  for (const auto& p : cloud.points) box.extend(p);
  double height = box.hi.z() - floor;
  NavMapOptions no;
  no.cell = s.map_cell_m / u;
  no.step = s.obstacle_low_m / u;
  no.height_limit = s.obstacle_high_m / u;
  no.robot_radius = s.robot_radius_m / u;
  if (mesh) {
    Aabb mb = mesh->bounds();
    floor = mb.lo.z();
    box.extend(Vec3(mb.lo.x(), mb.lo.y(), floor));
    box.extend(Vec3(mb.hi.x(), mb.hi.y(), floor));
    map = std::make_shared<NavMap>(*mesh, box, no);
  } else {
    map = std::make_shared<NavMap>(cloud.points, floor, height, box, no);
  }
  // The largest free region by flood fill.
  const int nx = map->nx(), ny = map->ny();
  std::vector<int> label(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), -1);
  std::vector<std::size_t> sizes;
  for (int start = 0; start < nx * ny; ++start) {
    if (label[static_cast<std::size_t>(start)] >= 0 || map->occupied_cell(start % nx, start / nx)) continue;
    int id = static_cast<int>(sizes.size());
    sizes.push_back(0);
    std::vector<int> stack{start};
    label[static_cast<std::size_t>(start)] = id;
    while (!stack.empty()) {
      int c = stack.back();
      stack.pop_back();
      ++sizes.back();
      int x = c % nx, y = c / nx;
      const int nb[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= nx || q[1] >= ny) continue;
        int n = q[1] * nx + q[0];
        if (label[static_cast<std::size_t>(n)] >= 0 || map->occupied_cell(q[0], q[1])) continue;
        label[static_cast<std::size_t>(n)] = id;
        stack.push_back(n);
      }
    }
  }
  drivable.assign(label.size(), 0);
  if (!sizes.empty()) {
    int best = static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
    for (std::size_t i = 0; i < label.size(); ++i) drivable[i] = label[i] == best;
  }
}

bool ExploreScene::can_drive(double x, double y) const {
  int ix = static_cast<int>(std::floor((x - map->x0()) / map->cell()));
  int iy = static_cast<int>(std::floor((y - map->y0()) / map->cell()));
  if (ix < 0 || iy < 0 || ix >= map->nx() || iy >= map->ny()) return false;
  return drivable[static_cast<std::size_t>(iy) * static_cast<std::size_t>(map->nx()) + static_cast<std::size_t>(ix)] !=
         0;
}

PlannerSettings ground_planner_settings(const ExploreScene& sc, const ExploreSettings& s) {
  const NavMap& map = *sc.map;
  PlannerSettings ps;
  ps.space = TourSpace::Ground;
  ps.safety_radius = s.robot_radius_m / s.metres_per_unit;
  ps.bounds.lo = Vec3(map.x0(), map.y0(), sc.floor);
  ps.bounds.hi = Vec3(map.x0() + map.nx() * map.cell(), map.y0() + map.ny() * map.cell(), sc.floor + 1);
  ps.roadmap_samples = 800;
  ps.seed = static_cast<std::uint32_t>(s.seed);
  return ps;
}

std::vector<Vec3> start_positions(const ExploreScene& sc, const ExploreSettings& s, const PathPlanner& planner,
                                  int nrobots) {
  const double u = s.metres_per_unit;
  const NavMap& map = *sc.map;
  const double cam_z = sc.floor + s.camera_height_m / u;
  // The start: given, or the free cell nearest the cloud's centre; robots
  // spawn close to each other on free cells around it.
  Vec3 centre = Vec3::Zero();
  for (const auto& p : sc.cloud.points) centre += p;
  centre /= static_cast<double>(sc.cloud.points.size());
  if (!s.start.empty()) {
    double x = 0, y = 0;
    if (std::sscanf(s.start.c_str(), "%lf,%lf", &x, &y) != 2) throw InputError("", "--start", "expected x,y");
    centre = Vec3(x, y, 0);
  }
  std::vector<Vec3> free_cells;
  for (int iy = 0; iy < map.ny(); ++iy)
    for (int ix = 0; ix < map.nx(); ++ix)
      if (sc.drivable[static_cast<std::size_t>(iy) * static_cast<std::size_t>(map.nx()) + static_cast<std::size_t>(ix)])
        free_cells.emplace_back(map.x0() + (ix + 0.5) * map.cell(), map.y0() + (iy + 0.5) * map.cell(), cam_z);
  if (free_cells.empty()) throw InputError(sc.source, "", "the navigation map has no free cell");
  std::stable_sort(free_cells.begin(), free_cells.end(), [&](const Vec3& a, const Vec3& b) {
    return std::hypot(a.x() - centre.x(), a.y() - centre.y()) < std::hypot(b.x() - centre.x(), b.y() - centre.y());
  });
  if (!s.start.empty() && std::hypot(free_cells[0].x() - centre.x(), free_cells[0].y() - centre.y()) > 2 * map.cell())
    throw InputError("", "--start", "is not on a free cell of the navigation map");

  std::vector<Vec3> starts;
  {
    const double spacing = std::max(2 * s.robot_radius_m / u + map.cell(), 1.0 / u);
    for (const auto& c : free_cells) {
      bool far_enough =
          std::all_of(starts.begin(), starts.end(), [&](const Vec3& q) { return (q - c).norm() >= spacing; });
      if (far_enough && (starts.empty() || planner.motion_valid(starts[0], c))) starts.push_back(c);
      if (static_cast<int>(starts.size()) == nrobots) break;
    }
    if (static_cast<int>(starts.size()) < nrobots)
      throw InputError(sc.source, "", "not enough free room to place the robots");
  }
  return starts;
}

PointCloud sample_facades(const TriMesh& m, double density, std::uint64_t seed, const std::string& source) {
  TriMesh facades;
  facades.vertices = m.vertices;
  for (const auto& t : m.triangles) {
    Vec3 n = (m.vertices[static_cast<std::size_t>(t[1])] - m.vertices[static_cast<std::size_t>(t[0])])
                 .cross(m.vertices[static_cast<std::size_t>(t[2])] - m.vertices[static_cast<std::size_t>(t[0])]);
    if (n.norm() > 0 && std::abs(n.normalized().z()) < 0.5) facades.triangles.push_back(t);
  }
  return sample_mesh_points(facades, density, seed, source);
}

namespace {

struct Robot {
  Pose pose;
  Pose target;
  double cost = 0;  // metres of budget used on arrival at `target`
  bool active = true;
  bool travelling = false;
  std::vector<Vec3> pending_path;
  double pending_rotation = 0;
  std::vector<std::int64_t> target_voxels;  // what the target pose will observe (coordination)
};

// Voxels in range of a position with their directions: computed once per
// candidate position, then filtered per orientation.
struct RangeVoxel {
  std::int64_t k;
  double az, el;
  double value;  // (c + beta rho(E)) U of eq. (15)
  int bin;
};

}  // namespace

namespace {

// One exploration run (Tamassia et al. §IV): robots observe, then each in
// turn of arrival commits to its next pose — by the descriptor's utility
// (eq. 9, 15) for the coordinated and uncoordinated strategies, at random
// for the random baselines — until the budget leaves no reachable pose.
class Exploration {
 public:
  Exploration(const ExploreScene& sc, const ExploreSettings& s, Strategy strategy, int nrobots);
  ExploreResult run();

 private:
  struct Cand {
    double utility, gain, move;
    Pose h;
  };

  void observe_at(std::size_t r, const Pose& h, double distance);
  double expected(const Descriptor& d, std::int64_t k, int b) const;
  double ramp(double e, double mu) const;
  std::vector<RangeVoxel> range_voxels(const Descriptor& d, const Vec3& t) const;
  double remaining(std::size_t r) const { return s_.budget_m - robots_[r].cost; }
  Descriptor& descriptor_of(std::size_t r) { return *desc_[strategy_ == Strategy::Coordinated ? 0 : r]; }
  bool choose(std::size_t r);
  bool choose_random(std::size_t r);
  bool choose_by_descriptor(std::size_t r);
  std::vector<std::uint8_t> claimed_bins(std::size_t r, const Descriptor& d) const;
  std::vector<Vec3> positions_within(const Robot& R, double reach) const;
  std::vector<Cand> candidates(const Robot& R, Descriptor& d, const std::vector<Vec3>& positions,
                               const std::vector<std::uint8_t>& claimed);
  bool commit_best(std::size_t r, const std::vector<Cand>& cands);
  void arrive(std::size_t r);

  const ExploreScene& sc_;
  const ExploreSettings& s_;
  const Strategy strategy_;
  const double u_;
  const SensedScene& sensed_;
  const VoxelGrid& g_;
  const CameraModel& cam_;
  const double cam_z_;
  const bool descriptor_driven_;
  std::mt19937_64 rng_;
  PathPlanner planner_;
  std::vector<Robot> robots_;
  std::vector<std::unique_ptr<Descriptor>> desc_;
  std::vector<double> yaws_;
  ExploreResult res_;
  std::vector<std::uint8_t> seen_;
  std::size_t seen_count_ = 0;
};

Exploration::Exploration(const ExploreScene& sc, const ExploreSettings& s, Strategy strategy, int nrobots)
    : sc_(sc),
      s_(s),
      strategy_(strategy),
      u_(s.metres_per_unit),
      sensed_(*sc.sensed),
      g_(sc.sensed->grid),
      cam_(sc.camera),
      cam_z_(sc.floor + s.camera_height_m / s.metres_per_unit),
      descriptor_driven_(strategy == Strategy::Coordinated || strategy == Strategy::Uncoordinated),
      rng_(s.seed),
      planner_(sc.map, ground_planner_settings(sc, s)),
      robots_(static_cast<std::size_t>(nrobots)),
      seen_(sc.cloud.points.size(), 0) {
  const std::vector<Vec3> starts = start_positions(sc, s, planner_, nrobots);
  for (int r = 0; r < nrobots; ++r) {
    robots_[static_cast<std::size_t>(r)].pose.t = starts[static_cast<std::size_t>(r)];
    robots_[static_cast<std::size_t>(r)].pose.yaw = rad(360.0 * r / nrobots) - std::numbers::pi;
  }
  if (descriptor_driven_) {
    const std::size_t count = strategy == Strategy::Coordinated ? 1 : robots_.size();
    for (std::size_t k = 0; k < count; ++k) desc_.push_back(std::make_unique<Descriptor>(g_, s.sigma_deg));
  }
  for (double a = -180; a < 180 - 1e-9; a += s.sigma_deg) yaws_.push_back(rad(a));
  res_.strategy = strategy;
  res_.robots.resize(robots_.size());
}

void Exploration::observe_at(std::size_t r, const Pose& h, double distance) {
  ++res_.observations;
  const auto pts = sensed_.visible_points(cam_, h);
  for (auto i : pts)
    if (!seen_[i]) {
      seen_[i] = 1;
      ++seen_count_;
    }
  if (descriptor_driven_) observe(descriptor_of(r), sensed_, h, pts, sensed_.visible_voxels(cam_, h));
  const double fraction = static_cast<double>(seen_count_) / static_cast<double>(seen_.size());
  res_.robots[r].stops.push_back({h, distance, fraction});
  res_.curve.push_back({distance, fraction});
}

// eq. (11): expected points of voxel k in bin b from its neighbours' F.
double Exploration::expected(const Descriptor& d, std::int64_t k, int b) const {
  int x, y, z;
  g_.coords(k, x, y, z);
  double sum = 0;
  int K = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy && !dz) continue;
        int X = x + dx, Y = y + dy, Z = z + dz;
        if (X < 0 || Y < 0 || Z < 0 || X >= g_.nx || Y >= g_.ny || Z >= g_.nz) continue;
        ++K;
        std::uint32_t f = d.F(g_.index(X, Y, Z), b);
        if (f) sum += std::exp(-0.5 * static_cast<double>(dx * dx + dy * dy + dz * dz)) * f;  // N(d), sd = one voxel
      }
  return K ? sum / K : 0.0;
}

// The ramp rho_{mu_occ, p} of eq. (15): 0 up to p mu (noise), 1 from mu on
// (plenty of points says nothing more), linear between (our reading of the
// paper's "soft thresholding").
double Exploration::ramp(double e, double mu) const {
  if (mu <= 0) return 0.0;
  return std::clamp((e - s_.p * mu) / ((1 - s_.p) * mu), 0.0, 1.0);
}

// The voxels in range of position t that still have something to give (U > 0, eq. 14), with their value.
std::vector<RangeVoxel> Exploration::range_voxels(const Descriptor& d, const Vec3& t) const {
  std::vector<RangeVoxel> out;
  const double mu = d.mu_occ();
  const int rr = static_cast<int>(std::ceil(cam_.far / g_.size)) + 1;
  const Vec3 q = (t - g_.origin) / g_.size;
  const int cx = static_cast<int>(std::floor(q.x())), cy = static_cast<int>(std::floor(q.y())),
            cz = static_cast<int>(std::floor(q.z()));
  for (int z = std::max(0, cz - rr); z <= std::min(g_.nz - 1, cz + rr); ++z)
    for (int y = std::max(0, cy - rr); y <= std::min(g_.ny - 1, cy + rr); ++y)
      for (int x = std::max(0, cx - rr); x <= std::min(g_.nx - 1, cx + rr); ++x) {
        auto k = g_.index(x, y, z);
        Vec3 r = g_.centre(k) - t;
        double dist = r.norm();
        if (!(dist < cam_.far) || !(dist > cam_.near)) continue;
        int b = d.bin(t - g_.centre(k));
        if (d.cov(k, b, s_.tau) != 0) continue;  // U = 0 (eq. 14): nothing to gain
        double value = s_.c + s_.beta * ramp(expected(d, k, b), mu);
        out.push_back({k, std::atan2(r.y(), r.x()), std::atan2(r.z(), std::hypot(r.x(), r.y())), value, b});
      }
  return out;
}

// Commits robot r to its best next pose; false when it has none left.
bool Exploration::choose(std::size_t r) { return descriptor_driven_ ? choose_by_descriptor(r) : choose_random(r); }

// The random baselines: a random reachable position one step away, a random yaw.
bool Exploration::choose_random(std::size_t r) {
  Robot& R = robots_[r];
  std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi);
  const double step = s_.random_step_m / u_;
  for (int attempt = 0; attempt < 60; ++attempt) {
    double a = ang(rng_);
    Vec3 t = R.pose.t + step * Vec3(std::cos(a), std::sin(a), 0);
    if (!sc_.can_drive(t.x(), t.y())) continue;
    Pose h{t, 0, yaws_[static_cast<std::size_t>(rng_() % yaws_.size())]};
    double rot = strategy_ == Strategy::SemiRandom ? rad(s_.sigma_deg) * static_cast<double>(yaws_.size() - 1)
                                                   : ang_delta(R.pose.yaw, h.yaw);
    PlannedPath p = planner_.plan(R.pose.t, t);
    if (!p.found) continue;
    double cost = p.length * u_ + s_.rotation_cost_m * rot;
    if (cost > remaining(r)) continue;
    R.target = h;
    R.pending_path = p.states;
    R.cost += cost;
    return true;
  }
  return false;
}

// What the other robots' next poses will observe (coordinated, §IV-B), by
// (voxel, direction bin): the paper discounts whole voxels
// (claim_whole_voxels); by default only the bin each voxel will be seen
// from, since the utility a voxel yields in eq. (15) is that of one bin.
std::vector<std::uint8_t> Exploration::claimed_bins(std::size_t r, const Descriptor& d) const {
  std::vector<std::uint8_t> claimed;
  if (strategy_ != Strategy::Coordinated || robots_.size() < 2) return claimed;
  const auto bins = static_cast<std::size_t>(d.bins());
  claimed.assign(g_.count() * bins, 0);
  for (std::size_t o = 0; o < robots_.size(); ++o)
    if (o != r && robots_[o].active && robots_[o].travelling)
      for (auto k : robots_[o].target_voxels) {
        const std::size_t first = static_cast<std::size_t>(k) * bins;
        if (s_.claim_whole_voxels)
          std::fill_n(claimed.begin() + static_cast<std::ptrdiff_t>(first), bins, 1);
        else
          claimed[first + static_cast<std::size_t>(d.bin(robots_[o].target.t - g_.centre(k)))] = 1;
      }
  return claimed;
}

// The robot's own position and the drivable lattice points within `reach`.
std::vector<Vec3> Exploration::positions_within(const Robot& R, double reach) const {
  std::vector<Vec3> positions{R.pose.t};
  const double lat = s_.lattice_m / u_;
  const int n = static_cast<int>(std::ceil(reach / lat));
  for (int iy = -n; iy <= n; ++iy)
    for (int ix = -n; ix <= n; ++ix) {
      if (!ix && !iy) continue;
      Vec3 t = R.pose.t + lat * Vec3(ix, iy, 0);
      if (std::hypot(t.x() - R.pose.t.x(), t.y() - R.pose.t.y()) <= reach && sc_.can_drive(t.x(), t.y()))
        positions.push_back(t);
    }
  return positions;
}

// Every pose (position x tilt x yaw) with a positive gain, its utility by eq. (9).
std::vector<Exploration::Cand> Exploration::candidates(const Robot& R, Descriptor& d,
                                                       const std::vector<Vec3>& positions,
                                                       const std::vector<std::uint8_t>& claimed) {
  const double half = 0.5 * rad(cam_.fov_deg);
  const auto bins = static_cast<std::size_t>(d.bins());
  std::vector<Cand> cands;
  for (const auto& t : positions) {
    const auto rv = range_voxels(d, t);
    const double move = std::hypot(t.x() - R.pose.t.x(), t.y() - R.pose.t.y()) * u_;
    for (double tilt_deg : s_.tilts_deg)
      for (double yaw : yaws_) {
        const double tilt = rad(tilt_deg);
        double gain = 0;
        ++res_.poses_evaluated;
        for (const auto& v : rv)
          if ((claimed.empty() || !claimed[static_cast<std::size_t>(v.k) * bins + static_cast<std::size_t>(v.bin)]) &&
              ang_delta(yaw, v.az) <= half && ang_delta(tilt, v.el) <= half)
            gain += v.value;  // eq. (15)
        if (gain <= 0) continue;
        const double turn = ang_delta(R.pose.tilt, tilt) + ang_delta(R.pose.yaw, yaw);
        cands.push_back({s_.A * gain - s_.B * move - s_.C * turn, gain, move, Pose{t, tilt, yaw}});  // eq. (9)
      }
  }
  std::stable_sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.utility > b.utility; });
  return cands;
}

// The best candidate whose path fits the remaining budget becomes robot r's target.
bool Exploration::commit_best(std::size_t r, const std::vector<Cand>& cands) {
  Robot& R = robots_[r];
  for (const auto& c : cands) {
    const double rot = ang_delta(R.pose.tilt, c.h.tilt) + ang_delta(R.pose.yaw, c.h.yaw);
    if (c.move + s_.rotation_cost_m * rot > remaining(r)) continue;
    PlannedPath p = c.move > 0 ? planner_.plan(R.pose.t, c.h.t) : PlannedPath{true, true, 0, {R.pose.t, R.pose.t}};
    if (!p.found) continue;
    const double cost = p.length * u_ + s_.rotation_cost_m * rot;
    if (cost > remaining(r)) continue;
    R.target = c.h;
    R.pending_path = p.states;
    R.cost += cost;
    R.target_voxels = sensed_.visible_voxels(cam_, c.h);
    return true;
  }
  return false;
}

// The descriptor strategies: the best pose within a reach that doubles
// until a pose fits or the whole map (or budget) is in reach.
bool Exploration::choose_by_descriptor(std::size_t r) {
  Descriptor& d = descriptor_of(r);
  ++res_.decisions;
  const std::vector<std::uint8_t> claimed = claimed_bins(r, d);
  const NavMap& map = *sc_.map;
  const double diag = std::hypot(map.nx() * map.cell(), map.ny() * map.cell());
  for (double reach = s_.reach_m / u_;; reach *= 2) {
    if (commit_best(r, candidates(robots_[r], d, positions_within(robots_[r], reach), claimed))) return true;
    if (reach >= diag || reach * u_ >= s_.budget_m) return false;
  }
}

// Robot r reaches its target: its path is recorded, it observes, and chooses again.
void Exploration::arrive(std::size_t r) {
  Robot& R = robots_[r];
  R.travelling = false;
  auto& path = res_.robots[r].path;
  for (std::size_t k = 1; k < R.pending_path.size(); ++k)
    path.push_back(Vec3(R.pending_path[k].x(), R.pending_path[k].y(), cam_z_));
  R.pose = R.target;
  R.pose.t.z() = cam_z_;
  if (strategy_ == Strategy::SemiRandom) {
    // All rotations at each stop (their cost was charged with the move).
    for (double yaw : yaws_) observe_at(r, Pose{R.pose.t, 0, yaw}, R.cost);
  } else {
    observe_at(r, R.pose, R.cost);
  }
  res_.robots[r].distance = R.cost;
  R.active = choose(r);
  R.travelling = R.active;
}

ExploreResult Exploration::run() {
  for (std::size_t r = 0; r < robots_.size(); ++r) observe_at(r, robots_[r].pose, 0);
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    res_.robots[r].path.push_back(robots_[r].pose.t);
    robots_[r].active = choose(r);
    robots_[r].travelling = robots_[r].active;
  }
  for (;;) {
    // The robot that arrives first (they move in parallel at one speed).
    std::size_t next = robots_.size();
    for (std::size_t r = 0; r < robots_.size(); ++r)
      if (robots_[r].active && (next == robots_.size() || robots_[r].cost < robots_[next].cost)) next = r;
    if (next == robots_.size()) break;
    arrive(next);
  }
  std::stable_sort(res_.curve.begin(), res_.curve.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  // The team's fraction is cumulative: make the curve a running maximum in distance order.
  double best = 0;
  for (auto& p : res_.curve) best = p.second = std::max(best, p.second);
  for (std::size_t i = 0; i < seen_.size(); ++i)
    if (seen_[i]) res_.observed.push_back(static_cast<std::uint32_t>(i));
  res_.observed_fraction = static_cast<double>(seen_count_) / static_cast<double>(seen_.size());
  return std::move(res_);
}

}  // namespace

ExploreResult explore(const ExploreScene& sc, const ExploreSettings& s, Strategy strategy, int nrobots) {
  if (nrobots < 1) throw InputError("", "--robots", "must be >= 1");
  if (strategy == Strategy::Offline)
    throw std::invalid_argument("the offline plan is explore/offline.hpp's offline_plan");
  return Exploration(sc, s, strategy, nrobots).run();
}

json settings_json(const ExploreSettings& s) {
  return {{"metres_per_unit", s.metres_per_unit},
          {"coordination", s.claim_whole_voxels ? "voxel" : "bin"},
          {"voxel_m", s.voxel_m},
          {"sigma_deg", s.sigma_deg},
          {"fov_deg", s.camera.fov_deg},
          {"near_m", s.camera.near},
          {"far_m", s.camera.far},
          {"incidence_deg", s.camera.incidence_deg},
          {"occluder_points", s.camera.occluder_points},
          {"tau", s.tau},
          {"beta", s.beta},
          {"c", s.c},
          {"p", s.p},
          {"A", s.A},
          {"B", s.B},
          {"C", s.C},
          {"budget_m", s.budget_m},
          {"rotation_cost_m", s.rotation_cost_m},
          {"camera_height_m", s.camera_height_m},
          {"reach_m", s.reach_m},
          {"lattice_m", s.lattice_m},
          {"tilts_deg", s.tilts_deg},
          {"random_step_m", s.random_step_m},
          {"robot_radius_m", s.robot_radius_m},
          {"map_cell_m", s.map_cell_m},
          {"obstacle_low_m", s.obstacle_low_m},
          {"obstacle_high_m", s.obstacle_high_m},
          {"start", s.start}};
}

json result_json(const ExploreScene& sc, const ExploreSettings& s, const ExploreResult& r) {
  json robots = json::array();
  for (std::size_t k = 0; k < r.robots.size(); ++k) {
    json stops = json::array(), path = json::array();
    for (const auto& st : r.robots[k].stops)
      stops.push_back({{"t", {st.pose.t.x(), st.pose.t.y(), st.pose.t.z()}},
                       {"tilt_deg", st.pose.tilt * 180 / std::numbers::pi},
                       {"yaw_deg", st.pose.yaw * 180 / std::numbers::pi},
                       {"distance_m", st.distance},
                       {"observed_fraction", st.observed_fraction}});
    for (const auto& p : r.robots[k].path) path.push_back({p.x(), p.y(), p.z()});
    robots.push_back({{"robot", k}, {"distance_m", r.robots[k].distance}, {"poses", stops}, {"path", path}});
  }
  json curve = json::array();
  for (const auto& [d, f] : r.curve) curve.push_back({d, f});
  return {{"format", "vpbench-explore/1"},
          {"source", sc.source},
          {"strategy", to_string(r.strategy)},
          {"robots", r.robots.size()},
          {"seed", s.seed},
          {"settings", settings_json(s)},
          {"scene",
           {{"points", sc.cloud.points.size()},
            {"input_points", sc.prepared.input},
            {"clipped", sc.prepared.clipped},
            {"sparse_dropped", sc.prepared.sparse_dropped},
            {"normals_estimated", sc.prepared.normals_estimated},
            {"normals_unreliable", sc.prepared.normals_unreliable},
            {"voxels", sc.sensed->grid.count()},
            {"floor", sc.floor},
            {"map_cells", sc.map->nx() * sc.map->ny()},
            {"map_occupied", sc.map->occupied_cells()}}},
          {"per_robot", robots},
          {"curve", {{"columns", {"distance_m", "observed_fraction"}}, {"points", curve}}},
          {"observed_points", r.observed},
          {"observed_fraction", r.observed_fraction}};
}

namespace {

// The map's pixels: obstacles grey, points green when observed and red
// otherwise, robot paths in colours with black start squares.
struct MapPicture {
  Image img;
  double sx;  // pixels a scene unit
  const NavMap& m;
  void put(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    auto* p = &img.rgb[3 * (static_cast<std::size_t>(img.height - 1 - y) * img.width + x)];  // north up
    p[0] = c[0], p[1] = c[1], p[2] = c[2];
  }
  void at(const Vec3& p, int& x, int& y) const {
    x = static_cast<int>((p.x() - m.x0()) * sx);
    y = static_cast<int>((p.y() - m.y0()) * sx);
  }
};

constexpr Rgb kObstacle{185, 185, 185}, kObserved{0, 160, 60}, kUnobserved{230, 90, 90};
constexpr std::array<Rgb, 5> kRobotColours{{{20, 40, 200}, {230, 120, 0}, {150, 0, 160}, {0, 150, 160}, {120, 80, 20}}};

void draw_cells_and_points(MapPicture& pic, const ExploreScene& sc, const std::vector<ExploreResult>& runs) {
  for (int y = 0; y < pic.img.height; ++y)
    for (int x = 0; x < pic.img.width; ++x) {
      int ix = static_cast<int>(x / pic.sx / pic.m.cell()), iy = static_cast<int>(y / pic.sx / pic.m.cell());
      if (ix < pic.m.nx() && iy < pic.m.ny() && pic.m.obstacle_cell(ix, iy)) pic.put(x, y, kObstacle);
    }
  std::vector<std::uint8_t> observed(sc.cloud.points.size(), 0);
  for (const auto& r : runs)
    for (auto i : r.observed) observed[i] = 1;
  for (std::size_t i = 0; i < sc.cloud.points.size(); ++i) {
    int x, y;
    pic.at(sc.cloud.points[i], x, y);
    pic.put(x, y, observed[i] ? kObserved : kUnobserved);
  }
}

// The paths, one colour a robot across all runs; the key's entries for them.
std::vector<KeyEntry> draw_paths(MapPicture& pic, const std::vector<ExploreResult>& runs) {
  std::vector<KeyEntry> key;
  std::size_t colour = 0;
  for (std::size_t run = 0; run < runs.size(); ++run)
    for (std::size_t k = 0; k < runs[run].robots.size(); ++k) {
      const auto& robot = runs[run].robots[k];
      const Rgb c = kRobotColours[colour++ % kRobotColours.size()];
      key.push_back({c,
                     runs.size() > 1 ? fmt::format("run {} robot {}", run + 1, k + 1) : fmt::format("robot {}", k + 1),
                     KeyEntry::Mark::Line});
      for (std::size_t q = 1; q < robot.path.size(); ++q) {
        int ax, ay, bx, by;
        pic.at(robot.path[q - 1], ax, ay);
        pic.at(robot.path[q], bx, by);
        int steps = std::max({1, std::abs(bx - ax), std::abs(by - ay)});
        for (int s = 0; s <= steps; ++s) {
          int x = ax + (bx - ax) * s / steps, y = ay + (by - ay) * s / steps;
          pic.put(x, y, c);
          pic.put(x + 1, y, c);
          pic.put(x, y + 1, c);
        }
      }
      if (!robot.path.empty()) {
        int x, y;
        pic.at(robot.path.front(), x, y);
        for (int dy = -3; dy <= 3; ++dy)
          for (int dx = -3; dx <= 3; ++dx) pic.put(x + dx, y + dy, {0, 0, 0});
      }
    }
  return key;
}

}  // namespace

void render_map_png(const ExploreScene& sc, const std::vector<ExploreResult>& runs, const std::string& path, int width,
                    double metres_per_unit) {
  const NavMap& m = *sc.map;
  const double sx = static_cast<double>(width) / (m.nx() * m.cell());
  const int height = std::max(1, static_cast<int>(std::lround(m.ny() * m.cell() * sx)));
  MapPicture pic{Image{width, height, std::vector<std::uint8_t>(3 * static_cast<std::size_t>(width) * height, 255)}, sx,
                 m};
  draw_cells_and_points(pic, sc, runs);
  std::vector<KeyEntry> key{{kObstacle, "obstacle"},
                            {kObserved, "point observed", KeyEntry::Mark::Dot},
                            {kUnobserved, "not observed", KeyEntry::Mark::Dot}};
  for (KeyEntry& e : draw_paths(pic, runs)) key.push_back(std::move(e));
  key.push_back({{0, 0, 0}, "start", KeyEntry::Mark::Dot});
  const double pixels_per_metre = sx / metres_per_unit;
  draw_metre_axes(pic.img, m.x0() * metres_per_unit, m.y0() * metres_per_unit, pixels_per_metre);
  draw_scale_bar(pic.img, width - width / 4 - 16, 16, pixels_per_metre, "m");
  const std::string source = std::filesystem::path(sc.source).filename().string();
  write_picture(with_caption(pic.img,
                         {fmt::format("{}: {} run(s), top view, north up, axes in metres", source, runs.size())}, key),
            path);
}

}  // namespace vp
