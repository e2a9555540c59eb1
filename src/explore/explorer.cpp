#include "explore/explorer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "core/error.hpp"
#include "report/render.hpp"
#include "tours/planner.hpp"

namespace vp {

using nlohmann::json;

namespace {
constexpr double kPi = std::numbers::pi;
double rad(double d) { return d * kPi / 180.0; }
}  // namespace

Strategy parse_strategy(const std::string& s) {
  if (s == "coordinated") return Strategy::Coordinated;
  if (s == "uncoordinated") return Strategy::Uncoordinated;
  if (s == "random") return Strategy::Random;
  if (s == "semi-random") return Strategy::SemiRandom;
  if (s == "offline") return Strategy::Offline;
  throw InputError("", "--strategy", "\"" + s + "\" is not coordinated, uncoordinated, random, semi-random, offline or all");
}

std::string to_string(Strategy s) {
  switch (s) {
    case Strategy::Coordinated: return "coordinated";
    case Strategy::Uncoordinated: return "uncoordinated";
    case Strategy::Random: return "random";
    case Strategy::SemiRandom: return "semi-random";
    case Strategy::Offline: return "offline";
  }
  return "?";
}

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
  return drivable[static_cast<std::size_t>(iy) * static_cast<std::size_t>(map->nx()) + static_cast<std::size_t>(ix)] != 0;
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
      bool far_enough = std::all_of(starts.begin(), starts.end(), [&](const Vec3& q) { return (q - c).norm() >= spacing; });
      if (far_enough && (starts.empty() || planner.motion_valid(starts[0], c))) starts.push_back(c);
      if (static_cast<int>(starts.size()) == nrobots) break;
    }
    if (static_cast<int>(starts.size()) < nrobots) throw InputError(sc.source, "", "not enough free room to place the robots");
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
  double cost = 0;         // metres of budget used on arrival at `target`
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

ExploreResult explore(const ExploreScene& sc, const ExploreSettings& s, Strategy strategy, int nrobots) {
  if (nrobots < 1) throw InputError("", "--robots", "must be >= 1");
  if (strategy == Strategy::Offline) throw std::invalid_argument("the offline plan is explore/offline.hpp's offline_plan");
  const double u = s.metres_per_unit;
  const SensedScene& sensed = *sc.sensed;
  const VoxelGrid& g = sensed.grid;
  const CameraModel& cam = sc.camera;
  const NavMap& map = *sc.map;
  const double cam_z = sc.floor + s.camera_height_m / u;
  std::mt19937_64 rng(s.seed);

  PathPlanner planner(sc.map, ground_planner_settings(sc, s));

  const std::vector<Vec3> starts = start_positions(sc, s, planner, nrobots);
  std::vector<Robot> robots(static_cast<std::size_t>(nrobots));
  {
    for (int r = 0; r < nrobots; ++r) {
      robots[static_cast<std::size_t>(r)].pose.t = starts[static_cast<std::size_t>(r)];
      robots[static_cast<std::size_t>(r)].pose.yaw = rad(360.0 * r / nrobots) - kPi;
    }
  }

  const bool descriptor_driven = strategy == Strategy::Coordinated || strategy == Strategy::Uncoordinated;
  std::vector<std::unique_ptr<Descriptor>> desc;
  if (descriptor_driven) {
    std::size_t count = strategy == Strategy::Coordinated ? 1 : robots.size();
    for (std::size_t k = 0; k < count; ++k) desc.push_back(std::make_unique<Descriptor>(g, s.sigma_deg));
  }
  auto descriptor_of = [&](std::size_t r) -> Descriptor& { return *desc[strategy == Strategy::Coordinated ? 0 : r]; };

  ExploreResult res;
  res.strategy = strategy;
  res.robots.resize(robots.size());
  std::vector<std::uint8_t> seen(sc.cloud.points.size(), 0);
  std::size_t seen_count = 0;
  const double total = static_cast<double>(sc.cloud.points.size());

  auto do_observe = [&](std::size_t r, const Pose& h, double distance) {
    ++res.observations;
    auto pts = sensed.visible_points(cam, h);
    for (auto i : pts)
      if (!seen[i]) {
        seen[i] = 1;
        ++seen_count;
      }
    if (descriptor_driven) observe(descriptor_of(r), sensed, h, pts, sensed.visible_voxels(cam, h));
    res.robots[r].stops.push_back({h, distance, static_cast<double>(seen_count) / total});
    res.curve.push_back({distance, static_cast<double>(seen_count) / total});
  };

  const std::vector<double> yaws = [&] {
    std::vector<double> y;
    for (double a = -180; a < 180 - 1e-9; a += s.sigma_deg) y.push_back(rad(a));
    return y;
  }();

  // eq. (11): expected points of voxel k in bin b from its neighbours' F.
  auto expected = [&](const Descriptor& d, std::int64_t k, int b) {
    int x, y, z;
    g.coords(k, x, y, z);
    double sum = 0;
    int K = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!dx && !dy && !dz) continue;
          int X = x + dx, Y = y + dy, Z = z + dz;
          if (X < 0 || Y < 0 || Z < 0 || X >= g.nx || Y >= g.ny || Z >= g.nz) continue;
          ++K;
          std::uint32_t f = d.F(g.index(X, Y, Z), b);
          if (f) sum += std::exp(-0.5 * static_cast<double>(dx * dx + dy * dy + dz * dz)) * f;  // N(d), sd = one voxel
        }
    return K ? sum / K : 0.0;
  };
  // The ramp rho_{mu_occ, p} of eq. (15): 0 up to p mu (noise), 1 from mu on
  // (plenty of points says nothing more), linear between (our reading of the
  // paper's "soft thresholding").
  auto ramp = [&](double e, double mu) {
    if (mu <= 0) return 0.0;
    return std::clamp((e - s.p * mu) / ((1 - s.p) * mu), 0.0, 1.0);
  };
  auto range_voxels = [&](const Descriptor& d, const Vec3& t) {
    std::vector<RangeVoxel> out;
    const double mu = d.mu_occ();
    int rr = static_cast<int>(std::ceil(cam.far / g.size)) + 1;
    Vec3 q = (t - g.origin) / g.size;
    int cx = static_cast<int>(std::floor(q.x())), cy = static_cast<int>(std::floor(q.y())), cz = static_cast<int>(std::floor(q.z()));
    for (int z = std::max(0, cz - rr); z <= std::min(g.nz - 1, cz + rr); ++z)
      for (int y = std::max(0, cy - rr); y <= std::min(g.ny - 1, cy + rr); ++y)
        for (int x = std::max(0, cx - rr); x <= std::min(g.nx - 1, cx + rr); ++x) {
          auto k = g.index(x, y, z);
          Vec3 r = g.centre(k) - t;
          double dist = r.norm();
          if (!(dist < cam.far) || !(dist > cam.near)) continue;
          int b = d.bin(t - g.centre(k));
          if (d.cov(k, b, s.tau) != 0) continue;  // U = 0 (eq. 14): nothing to gain
          double value = s.c + s.beta * ramp(expected(d, k, b), mu);
          out.push_back({k, std::atan2(r.y(), r.x()), std::atan2(r.z(), std::hypot(r.x(), r.y())), value, b});
        }
    return out;
  };

  auto remaining = [&](std::size_t r) { return s.budget_m - robots[r].cost; };

  // Commits robot r to its best next pose; false when it has none left.
  auto choose = [&](std::size_t r) -> bool {
    Robot& R = robots[r];
    const double half = 0.5 * rad(cam.fov_deg);
    if (!descriptor_driven) {
      std::uniform_real_distribution<double> ang(-kPi, kPi);
      const double step = s.random_step_m / u;
      for (int attempt = 0; attempt < 60; ++attempt) {
        double a = ang(rng);
        Vec3 t = R.pose.t + step * Vec3(std::cos(a), std::sin(a), 0);
        if (!sc.can_drive(t.x(), t.y())) continue;
        Pose h{t, 0, yaws[static_cast<std::size_t>(rng() % yaws.size())]};
        double rot = strategy == Strategy::SemiRandom ? rad(s.sigma_deg) * static_cast<double>(yaws.size() - 1)
                                                      : ang_delta(R.pose.yaw, h.yaw);
        PlannedPath p = planner.plan(R.pose.t, t);
        if (!p.found) continue;
        double cost = p.length * u + s.rotation_cost_m * rot;
        if (cost > remaining(r)) continue;
        R.target = h;
        R.pending_path = p.states;
        R.cost += cost;
        return true;
      }
      return false;
    }
    Descriptor& d = descriptor_of(r);
    ++res.decisions;
    // What the other robots' next poses will observe (coordinated, §IV-B):
    // the utility a voxel yields in eq. (15) is that of one direction bin, so
    // the discount is per (voxel, direction) — discounting whole voxels lost
    // to uncoordinated robots on the city at 2-3 robots (0.213 vs 0.239 at
    // 400 m); per direction it gains at 3 and 5 (docs/results.md).
    std::vector<std::uint8_t> claimed;
    if (strategy == Strategy::Coordinated && robots.size() > 1) {
      claimed.assign(g.count() * static_cast<std::size_t>(d.bins()), 0);
      for (std::size_t o = 0; o < robots.size(); ++o)
        if (o != r && robots[o].active && robots[o].travelling)
          for (auto k : robots[o].target_voxels)
            claimed[static_cast<std::size_t>(k) * static_cast<std::size_t>(d.bins()) +
                    static_cast<std::size_t>(d.bin(robots[o].target.t - g.centre(k)))] = 1;
    }
    struct Cand {
      double utility, gain, move;
      Pose h;
    };
    for (double reach = s.reach_m / u; ; reach *= 2) {
      std::vector<Vec3> positions{R.pose.t};
      const double lat = s.lattice_m / u;
      int n = static_cast<int>(std::ceil(reach / lat));
      for (int iy = -n; iy <= n; ++iy)
        for (int ix = -n; ix <= n; ++ix) {
          if (!ix && !iy) continue;
          Vec3 t = R.pose.t + lat * Vec3(ix, iy, 0);
          if (std::hypot(t.x() - R.pose.t.x(), t.y() - R.pose.t.y()) <= reach && sc.can_drive(t.x(), t.y()))
            positions.push_back(t);
        }
      std::vector<Cand> cands;
      for (const auto& t : positions) {
        auto rv = range_voxels(d, t);
        double move = std::hypot(t.x() - R.pose.t.x(), t.y() - R.pose.t.y()) * u;
        for (double tilt_deg : s.tilts_deg)
          for (double yaw : yaws) {
            double tilt = rad(tilt_deg), gain = 0;
            ++res.poses_evaluated;
            for (const auto& v : rv)
              if ((claimed.empty() || !claimed[static_cast<std::size_t>(v.k) * static_cast<std::size_t>(d.bins()) + static_cast<std::size_t>(v.bin)]) && ang_delta(yaw, v.az) <= half &&
                  ang_delta(tilt, v.el) <= half)
                gain += v.value;  // eq. (15)
            if (gain <= 0) continue;
            double turn = ang_delta(R.pose.tilt, tilt) + ang_delta(R.pose.yaw, yaw);
            cands.push_back({s.A * gain - s.B * move - s.C * turn, gain, move, Pose{t, tilt, yaw}});  // eq. (9)
          }
      }
      std::stable_sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.utility > b.utility; });
      for (const auto& c : cands) {
        double rot = ang_delta(R.pose.tilt, c.h.tilt) + ang_delta(R.pose.yaw, c.h.yaw);
        if (c.move + s.rotation_cost_m * rot > remaining(r)) continue;
        PlannedPath p = c.move > 0 ? planner.plan(R.pose.t, c.h.t) : PlannedPath{true, true, 0, {R.pose.t, R.pose.t}};
        if (!p.found) continue;
        double cost = p.length * u + s.rotation_cost_m * rot;
        if (cost > remaining(r)) continue;
        R.target = c.h;
        R.pending_path = p.states;
        R.cost += cost;
        R.target_voxels = sensed.visible_voxels(cam, c.h);
        return true;
      }
      const double diag = std::hypot(map.nx() * map.cell(), map.ny() * map.cell());
      if (reach >= diag || reach * u >= s.budget_m) return false;
    }
  };

  for (std::size_t r = 0; r < robots.size(); ++r) do_observe(r, robots[r].pose, 0);
  for (std::size_t r = 0; r < robots.size(); ++r) {
    res.robots[r].path.push_back(robots[r].pose.t);
    robots[r].active = choose(r);
    robots[r].travelling = robots[r].active;
  }
  for (;;) {
    // The robot that arrives first (they move in parallel at one speed).
    std::size_t next = robots.size();
    for (std::size_t r = 0; r < robots.size(); ++r)
      if (robots[r].active && (next == robots.size() || robots[r].cost < robots[next].cost)) next = r;
    if (next == robots.size()) break;
    Robot& R = robots[next];
    R.travelling = false;
    auto& path = res.robots[next].path;
    for (std::size_t k = 1; k < R.pending_path.size(); ++k) path.push_back(Vec3(R.pending_path[k].x(), R.pending_path[k].y(), cam_z));
    R.pose = R.target;
    R.pose.t.z() = cam_z;
    if (strategy == Strategy::SemiRandom) {
      // All rotations at each stop (their cost was charged with the move).
      for (double yaw : yaws) do_observe(next, Pose{R.pose.t, 0, yaw}, R.cost);
    } else {
      do_observe(next, R.pose, R.cost);
    }
    res.robots[next].distance = R.cost;
    R.active = choose(next);
    R.travelling = R.active;
  }
  std::stable_sort(res.curve.begin(), res.curve.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  // The team's fraction is cumulative: make the curve a running maximum in distance order.
  double best = 0;
  for (auto& p : res.curve) best = p.second = std::max(best, p.second);
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (seen[i]) res.observed.push_back(static_cast<std::uint32_t>(i));
  res.observed_fraction = static_cast<double>(seen_count) / total;
  return res;
}

json settings_json(const ExploreSettings& s) {
  return {{"metres_per_unit", s.metres_per_unit}, {"voxel_m", s.voxel_m}, {"sigma_deg", s.sigma_deg},
          {"fov_deg", s.camera.fov_deg}, {"near_m", s.camera.near}, {"far_m", s.camera.far},
          {"incidence_deg", s.camera.incidence_deg}, {"occluder_points", s.camera.occluder_points},
          {"tau", s.tau}, {"beta", s.beta}, {"c", s.c}, {"p", s.p}, {"A", s.A}, {"B", s.B}, {"C", s.C},
          {"budget_m", s.budget_m}, {"rotation_cost_m", s.rotation_cost_m}, {"camera_height_m", s.camera_height_m},
          {"reach_m", s.reach_m}, {"lattice_m", s.lattice_m}, {"tilts_deg", s.tilts_deg},
          {"random_step_m", s.random_step_m}, {"robot_radius_m", s.robot_radius_m}, {"map_cell_m", s.map_cell_m},
          {"obstacle_low_m", s.obstacle_low_m}, {"obstacle_high_m", s.obstacle_high_m}, {"start", s.start}};
}

json result_json(const ExploreScene& sc, const ExploreSettings& s, const ExploreResult& r) {
  json robots = json::array();
  for (std::size_t k = 0; k < r.robots.size(); ++k) {
    json stops = json::array(), path = json::array();
    for (const auto& st : r.robots[k].stops)
      stops.push_back({{"t", {st.pose.t.x(), st.pose.t.y(), st.pose.t.z()}}, {"tilt_deg", st.pose.tilt * 180 / kPi},
                       {"yaw_deg", st.pose.yaw * 180 / kPi}, {"distance_m", st.distance},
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
          {"scene", {{"points", sc.cloud.points.size()}, {"input_points", sc.prepared.input},
                     {"clipped", sc.prepared.clipped}, {"sparse_dropped", sc.prepared.sparse_dropped},
                     {"normals_estimated", sc.prepared.normals_estimated},
                     {"normals_unreliable", sc.prepared.normals_unreliable}, {"voxels", sc.sensed->grid.count()},
                     {"floor", sc.floor}, {"map_cells", sc.map->nx() * sc.map->ny()},
                     {"map_occupied", sc.map->occupied_cells()}}},
          {"per_robot", robots},
          {"curve", {{"columns", {"distance_m", "observed_fraction"}}, {"points", curve}}},
          {"observed_points", r.observed},
          {"observed_fraction", r.observed_fraction}};
}

void render_map_png(const ExploreScene& sc, const std::vector<ExploreResult>& runs, const std::string& path, int width) {
  const NavMap& m = *sc.map;
  const double sx = static_cast<double>(width) / (m.nx() * m.cell());
  const int height = std::max(1, static_cast<int>(std::lround(m.ny() * m.cell() * sx)));
  Image img{width, height, std::vector<std::uint8_t>(3 * static_cast<std::size_t>(width) * height, 255)};
  auto put = [&](int x, int y, std::array<std::uint8_t, 3> c) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    auto* p = &img.rgb[3 * (static_cast<std::size_t>(height - 1 - y) * width + x)];  // north up
    p[0] = c[0], p[1] = c[1], p[2] = c[2];
  };
  auto px = [&](const Vec3& p, int& x, int& y) {
    x = static_cast<int>((p.x() - m.x0()) * sx);
    y = static_cast<int>((p.y() - m.y0()) * sx);
  };
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      int ix = static_cast<int>(x / sx / m.cell()), iy = static_cast<int>(y / sx / m.cell());
      if (ix < m.nx() && iy < m.ny() && m.obstacle_cell(ix, iy)) put(x, y, {185, 185, 185});
    }
  std::vector<std::uint8_t> observed(sc.cloud.points.size(), 0);
  for (const auto& r : runs)
    for (auto i : r.observed) observed[i] = 1;
  for (std::size_t i = 0; i < sc.cloud.points.size(); ++i) {
    int x, y;
    px(sc.cloud.points[i], x, y);
    put(x, y, observed[i] ? std::array<std::uint8_t, 3>{0, 160, 60} : std::array<std::uint8_t, 3>{230, 90, 90});
  }
  static constexpr std::array<std::array<std::uint8_t, 3>, 5> kColours{
      {{20, 40, 200}, {230, 120, 0}, {150, 0, 160}, {0, 150, 160}, {120, 80, 20}}};
  std::size_t colour = 0;
  for (const auto& r : runs)
    for (const auto& robot : r.robots) {
      auto c = kColours[colour++ % kColours.size()];
      for (std::size_t k = 1; k < robot.path.size(); ++k) {
        int ax, ay, bx, by;
        px(robot.path[k - 1], ax, ay);
        px(robot.path[k], bx, by);
        int steps = std::max({1, std::abs(bx - ax), std::abs(by - ay)});
        for (int s = 0; s <= steps; ++s) {
          int x = ax + (bx - ax) * s / steps, y = ay + (by - ay) * s / steps;
          put(x, y, c);
          put(x + 1, y, c);
          put(x, y + 1, c);
        }
      }
      if (!robot.path.empty()) {
        int x, y;
        px(robot.path.front(), x, y);
        for (int dy = -3; dy <= 3; ++dy)
          for (int dx = -3; dx <= 3; ++dx) put(x + dx, y + dy, {0, 0, 0});
      }
    }
  write_png(img, path);
}

}  // namespace vp
