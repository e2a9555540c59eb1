#include "explore/offline.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "solvers/solver.hpp"
#include "tours/order.hpp"
#include "tours/planner.hpp"

namespace vp {

ExploreResult offline_plan(const ExploreScene& sc, const ExploreSettings& s, int robots, const std::string& solver,
                           double lattice_m, OfflineReport* report) {
  constexpr double kPi = std::numbers::pi;
  const double u = s.metres_per_unit;
  const NavMap& map = *sc.map;
  const double cam_z = sc.floor + s.camera_height_m / u;
  // Candidates.
  std::vector<Pose> poses;
  const double step = lattice_m / u;
  for (double y = map.y0() + 0.5 * step; y < map.y0() + map.ny() * map.cell(); y += step)
    for (double x = map.x0() + 0.5 * step; x < map.x0() + map.nx() * map.cell(); x += step) {
      if (!sc.can_drive(x, y)) continue;
      for (double tilt : s.tilts_deg)
        for (double a = -180; a < 180 - 1e-9; a += s.sigma_deg)
          poses.push_back(Pose{Vec3(x, y, cam_z), tilt * kPi / 180, a * kPi / 180});
    }
  if (poses.empty()) throw InputError(sc.source, "", "no drivable candidate pose for the offline plan");
  // The instance: poses x points.
  Instance inst;
  inst.name = "offline:" + sc.source;
  inst.face_weight.assign(sc.cloud.points.size(), 1.0);
  for (const auto& h : poses) {
    auto pts = sc.sensed->visible_points(sc.camera, h);
    std::sort(pts.begin(), pts.end());
    for (auto i : pts) inst.set_faces.push_back(FaceId(static_cast<std::int32_t>(i)));
    inst.set_offsets.push_back(static_cast<std::int64_t>(inst.set_faces.size()));
    inst.view_cost.push_back(1.0);
  }
  inst.finalize("offline");
  RunOptions ro;
  ro.solver = solver;
  ro.rcc = 1.0;
  ro.time_limit = 60;
  ro.seed = s.seed;
  Solution sol = run_solver(inst, inst.name, ro);
  if (report) *report = {poses.size(), inst.nnz(), sol.selected.size(), solver};
  // Visit order on straight-line distances from the robots' common start
  // (the online runs' start positions).
  PathPlanner planner(sc.map, ground_planner_settings(sc, s));
  const std::vector<Vec3> starts = start_positions(sc, s, planner, robots);
  const Vec3 depot = starts.front();
  const std::size_t n = sol.selected.size();
  DistanceMatrix d(n + 1, std::vector<double>(n + 1, 0));
  auto pos = [&](std::size_t node) { return node == 0 ? depot : poses[sol.selected[node - 1].index()].t; };
  for (std::size_t i = 0; i <= n; ++i)
    for (std::size_t j = 0; j <= n; ++j) d[i][j] = std::hypot(pos(i).x() - pos(j).x(), pos(i).y() - pos(j).y());
  OrderOptions oo;
  oo.robots = robots;
  Ordering ord = order_views(d, oo);
  // Drive: each robot observes its poses in order while its budget lasts.
  ExploreResult out;
  out.strategy = Strategy::Offline;
  out.robots.resize(static_cast<std::size_t>(robots));
  std::vector<std::uint8_t> seen(sc.cloud.points.size(), 0);
  std::size_t seen_count = 0;
  const double total = static_cast<double>(sc.cloud.points.size());
  struct Event {
    double distance;
    std::size_t robot;
    Pose pose;
  };
  std::vector<Event> events;
  for (std::size_t r = 0; r < out.robots.size(); ++r) {
    Pose at{starts[r], 0, 0};
    double cost = 0;
    out.robots[r].path.push_back(at.t);
    events.push_back({0, r, at});
    for (std::size_t node : ord.tours[r]) {
      const Pose& h = poses[sol.selected[node - 1].index()];
      PlannedPath p = planner.plan(at.t, h.t);
      if (!p.found) continue;
      double c = p.length * u + s.rotation_cost_m * (std::abs(at.tilt - h.tilt) + ang_delta(at.yaw, h.yaw));
      if (cost + c > s.budget_m) break;
      cost += c;
      for (std::size_t k = 1; k < p.states.size(); ++k)
        out.robots[r].path.push_back(Vec3(p.states[k].x(), p.states[k].y(), cam_z));
      at = h;
      events.push_back({cost, r, h});
    }
    out.robots[r].distance = cost;
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.distance < b.distance; });
  for (const auto& e : events) {
    for (auto i : sc.sensed->visible_points(sc.camera, e.pose))
      if (!seen[i]) {
        seen[i] = 1;
        ++seen_count;
      }
    ++out.observations;
    out.robots[e.robot].stops.push_back({e.pose, e.distance, static_cast<double>(seen_count) / total});
    out.curve.push_back({e.distance, static_cast<double>(seen_count) / total});
  }
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (seen[i]) out.observed.push_back(static_cast<std::uint32_t>(i));
  out.observed_fraction = static_cast<double>(seen_count) / total;
  return out;
}

}  // namespace vp
