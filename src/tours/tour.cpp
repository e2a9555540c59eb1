#include "tours/tour.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <numeric>
#include <optional>
#include <sstream>
#include <tuple>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/json.hpp"
#include "visibility/ray_scene.hpp"

namespace vp {

using nlohmann::json;

namespace {

Vec3 parse_point(const std::string& s, const std::string& option) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, ',')) {
    char* end = nullptr;
    double x = std::strtod(part.c_str(), &end);
    if (end == part.c_str() || *end != '\0' || !std::isfinite(x))
      throw InputError("", option, "\"" + s + "\" is not x,y,z (three finite numbers)");
    v.push_back(x);
  }
  if (v.size() != 3) throw InputError("", option, "\"" + s + "\" is not x,y,z (three finite numbers)");
  return Vec3(v[0], v[1], v[2]);
}

json point_json(const Vec3& p) { return json::array({p.x(), p.y(), p.z()}); }

// The solution's views, each once, in its order.
std::vector<ViewId> distinct_views(const Instance& inst, const Solution& sol, const std::string& solution_path) {
  std::vector<ViewId> chosen;
  std::set<std::int32_t> seen;
  for (ViewId v : sol.selected) {
    if (v.index() >= inst.num_views())
      throw InputError(solution_path, "", fmt::format("view {} out of range", v.value()));
    if (seen.insert(v.value()).second) chosen.push_back(v);
  }
  return chosen;
}

// The start given as x,y,z (not "auto" or "view:ID").
std::optional<Vec3> given_start(const TourSettings& s) {
  if (s.start == "auto" || s.start.rfind("view:", 0) == 0) return std::nullopt;
  return parse_point(s.start, "--start");
}

// The planner's box: the mesh, the chosen views and a given start, padded.
Aabb planning_box(const Instance& inst, const std::vector<ViewId>& chosen, const TourSettings& s,
                  const std::optional<Vec3>& given, double* pad) {
  Aabb box = inst.mesh.bounds();
  for (ViewId v : chosen) box.extend(inst.views[v.index()].position);
  if (given) box.extend(*given);
  *pad = s.padding * box.diagonal();
  box.lo -= Vec3::Constant(*pad);
  box.hi += Vec3::Constant(*pad);
  return box;
}

// The start: given, a chosen view, or a take-off point outside the scene.
Vec3 start_point(const Instance& inst, const std::vector<ViewId>& chosen, const TourSettings& s,
                 const std::optional<Vec3>& given, const PathPlanner& planner, const PlannerSettings& ps, double pad) {
  Vec3 start = Vec3::Zero();
  if (given) {
    start = *given;
  } else if (s.start == "auto") {
    const Aabb& box = ps.bounds;
    start = Vec3(box.centre().x(), box.lo.y() + 0.5 * pad, inst.mesh.bounds().lo.z() + 2 * ps.safety_radius);
    if (!planner.valid(start)) {
      if (chosen.empty())
        throw InputError("", "--start", "the automatic start is not free and the solution has no view");
      start = inst.views[chosen.front().index()].position;
    }
  } else if (s.start.rfind("view:", 0) == 0) {
    char* end = nullptr;
    const long id = std::strtol(s.start.c_str() + 5, &end, 10);
    if (end == s.start.c_str() + 5 || *end || id < 0 || static_cast<std::size_t>(id) >= inst.num_views())
      throw InputError("", "--start", "\"" + s.start + "\" is not view:ID with a valid view id");
    start = inst.views[static_cast<std::size_t>(id)].position;
  }
  if (!planner.valid(start))
    throw InputError("", "--start",
                     fmt::format("({:.3f}, {:.3f}, {:.3f}) is not a free position (clearance {} needed)", start.x(),
                                 start.y(), start.z(), ps.safety_radius));
  return start;
}

// The path queries between the start and the reachable views (node 0 is the
// start, node k the k-th reachable view), under the planning time budget,
// with progress every 2 s.
class LegTable {
 public:
  using Clock = std::chrono::steady_clock;
  LegTable(const Instance& inst, PathPlanner& planner, const TourSettings& s, TourPlan& plan, std::size_t chosen,
           Clock::time_point t0)
      : inst_(inst),
        planner_(planner),
        s_(s),
        plan_(plan),
        total_(chosen + chosen * (chosen - (chosen == 0 ? 0 : 1)) / 2),
        t0_(t0),
        last_print_(t0) {}

  // Legs from the start decide reachability.
  void from_start(const std::vector<ViewId>& chosen, const Vec3& start);
  // Every pair of reachable views; one without a path goes through the start.
  void between_views();

  std::vector<ViewId> reach;  // node k + 1
  DistanceMatrix d;
  std::vector<std::vector<TourLeg>> legs;

  void report() const {
    if (s_.verbose)
      fmt::print(stderr, "tour: {}/{} path queries ({} straight, {} planned, roadmap {} vertices), {:.1f} s\n", done_,
                 total_, plan_.straight, plan_.planned, planner_.roadmap_vertices(), elapsed());
  }

 private:
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }
  void tick() {
    ++done_;
    ++plan_.queries;
    if (elapsed() > s_.total_time)
      throw InputError(
          "", "--total-time",
          fmt::format("planning needs more than {} s ({} of {} queries done); raise it", s_.total_time, done_, total_));
    if (Clock::now() - last_print_ > std::chrono::seconds(2)) {
      report();
      last_print_ = Clock::now();
    }
  }
  void count(const PlannedPath& p) { (p.straight ? plan_.straight : plan_.planned)++; }

  const Instance& inst_;
  PathPlanner& planner_;
  const TourSettings& s_;
  TourPlan& plan_;
  const std::size_t total_;
  std::size_t done_ = 0;
  const Clock::time_point t0_;  // the start of planning: --total-time counts from it
  Clock::time_point last_print_;
};

void LegTable::from_start(const std::vector<ViewId>& chosen, const Vec3& start) {
  std::vector<PlannedPath> paths;
  for (ViewId v : chosen) {
    const Vec3& p = inst_.views[v.index()].position;
    PlannedPath path = planner_.valid(p) ? planner_.plan(start, p) : PlannedPath{};
    tick();
    if (!path.found) {
      plan_.unreachable.push_back(v);
      continue;
    }
    count(path);
    reach.push_back(v);
    paths.push_back(std::move(path));
  }
  const std::size_t n = reach.size();
  d.assign(n + 1, std::vector<double>(n + 1, 0.0));
  legs.assign(n + 1, std::vector<TourLeg>(n + 1));
  for (std::size_t i = 0; i < n; ++i) {
    d[0][i + 1] = d[i + 1][0] = paths[i].length;
    legs[0][i + 1] = {paths[i].states, paths[i].length, paths[i].straight};
    legs[i + 1][0] = legs[0][i + 1];
    std::reverse(legs[i + 1][0].states.begin(), legs[i + 1][0].states.end());
  }
}

void LegTable::between_views() {
  const std::size_t n = reach.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const PlannedPath path =
          planner_.plan(inst_.views[reach[i].index()].position, inst_.views[reach[j].index()].position);
      tick();
      TourLeg leg;
      if (path.found) {
        count(path);
        leg = {path.states, path.length, path.straight};
      } else {
        // Both ends reach the start, so a path through it always exists.
        ++plan_.via_start;
        leg.states = legs[i + 1][0].states;
        leg.states.insert(leg.states.end(), legs[0][j + 1].states.begin() + 1, legs[0][j + 1].states.end());
        leg.length = d[i + 1][0] + d[0][j + 1];
        leg.straight = false;
      }
      d[i + 1][j + 1] = d[j + 1][i + 1] = leg.length;
      legs[i + 1][j + 1] = leg;
      std::reverse(leg.states.begin(), leg.states.end());
      legs[j + 1][i + 1] = std::move(leg);
    }
}

// The robots' tours along the order's node sequences.
void assemble_tours(TourPlan& plan, const LegTable& t, const Ordering& ord, bool closed) {
  for (const auto& nodes : ord.tours) {
    RobotTour tour;
    tour.path.push_back(plan.start);
    std::size_t at = 0;
    double dist = 0;
    auto go = [&](std::size_t to) {
      const TourLeg& leg = t.legs[at][to];
      tour.path.insert(tour.path.end(), leg.states.begin() + 1, leg.states.end());
      dist += leg.length;
      at = to;
    };
    for (std::size_t node : nodes) {
      go(node);
      tour.views.push_back(t.reach[node - 1]);
      tour.arrival.push_back(dist);
    }
    if (closed && at != 0) go(0);
    tour.length = dist;
    plan.total_length += dist;
    plan.max_length = std::max(plan.max_length, dist);
    plan.tours.push_back(std::move(tour));
  }
}

}  // namespace

TourPlan plan_tours(const Instance& inst, const Solution& sol, const std::string& instance_path,
                    const std::string& solution_path, const TourSettings& s) {
  if (!inst.has_geometry() || inst.mesh.num_faces() == 0)
    throw InputError(instance_path, "", "carries no mesh and view poses (tours need an instance from vpbench extract)");
  if (!sol.instance_fingerprint.empty() && sol.instance_fingerprint != inst.fingerprint())
    throw InputError(solution_path, "",
                     fmt::format("is a solution for instance {}, not for {} ({})", sol.instance_fingerprint,
                                 instance_path, inst.fingerprint()));
  if (s.robots < 1) throw InputError("", "--robots", "must be >= 1");
  const auto t0 = std::chrono::steady_clock::now();
  TourPlan plan;
  plan.instance = instance_path;
  plan.instance_fingerprint = inst.fingerprint();
  plan.solution = solution_path;
  plan.solver = sol.solver;
  plan.settings = s;
  const std::vector<ViewId> chosen = distinct_views(inst, sol, solution_path);

  RayScene scene(inst.mesh);
  PlannerSettings ps = s.planner;
  if (ps.safety_radius <= 0) ps.safety_radius = 0.01 * inst.mesh.bounds().diagonal();
  double pad = 0;
  const std::optional<Vec3> given = given_start(s);
  ps.bounds = planning_box(inst, chosen, s, given, &pad);
  PathPlanner planner(scene, ps);
  plan.settings.planner = ps;
  plan.start = start_point(inst, chosen, s, given, planner, ps, pad);

  LegTable t(inst, planner, s, plan, chosen.size(), t0);
  t.from_start(chosen, plan.start);
  t.between_views();
  t.report();
  plan.roadmap_vertices = planner.roadmap_vertices();

  OrderOptions oo;
  oo.closed = s.closed;
  oo.robots = s.robots;
  oo.objective = s.objective;
  const Ordering ord = order_views(t.d, oo);
  std::vector<std::size_t> all(t.reach.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k + 1;
  plan.nn_length = route_length(t.d, nearest_neighbour(t.d, all), s.closed);
  assemble_tours(plan, t, ord, s.closed);
  plan.planning_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

json to_json(const TourPlan& t, const json& summary) {
  const auto& s = t.settings;
  const auto& ps = s.planner;
  json tours = json::array();
  for (std::size_t r = 0; r < t.tours.size(); ++r) {
    json views = json::array(), path = json::array();
    for (ViewId v : t.tours[r].views) views.push_back(v.value());
    for (const auto& p : t.tours[r].path) path.push_back(point_json(p));
    tours.push_back({{"robot", r},
                     {"views", views},
                     {"arrival", t.tours[r].arrival},
                     {"length", t.tours[r].length},
                     {"path", path}});
  }
  json unreachable = json::array();
  for (ViewId v : t.unreachable) unreachable.push_back(v.value());
  json settings = {{"planner", ps.planner},
                   {"safety_radius", ps.safety_radius},
                   {"bounds", {point_json(ps.bounds.lo), point_json(ps.bounds.hi)}},
                   {"roadmap_samples", ps.roadmap_samples},
                   {"growth_rounds", ps.growth_rounds},
                   {"tree_iterations", ps.tree_iterations},
                   {"padding", s.padding},
                   {"robots", s.robots},
                   {"closed", s.closed},
                   {"objective", s.objective == TourObjective::MinMax ? "minmax" : "sum"},
                   {"start", s.start}};
  if (ps.space == TourSpace::Ground)
    settings["navigation_map"] = {{"cell", ps.nav.cell}, {"step", ps.nav.step}, {"height_limit", ps.nav.height_limit}};
  return {{"format", "vpbench-tour/1"},
          {"instance", t.instance},
          {"instance_fingerprint", t.instance_fingerprint},
          {"solution", t.solution},
          {"solver", t.solver},
          {"space", to_string(ps.space)},
          {"settings", settings},
          {"seed", ps.seed},
          {"start", point_json(t.start)},
          {"tours", tours},
          {"total_length", t.total_length},
          {"max_length", t.max_length},
          {"unreachable", unreachable},
          {"nearest_neighbour_length", t.nn_length},
          {"planning",
           {{"queries", t.queries},
            {"straight", t.straight},
            {"planned", t.planned},
            {"via_start", t.via_start},
            {"roadmap_vertices", t.roadmap_vertices}}},
          {"planning_s", t.planning_s},
          {"summary", summary}};
}

void write_tour(const TourPlan& t, const json& summary, const std::string& path) {
  json j = to_json(t, summary);
  write_file_atomic(path, [&](std::ostream& o) { o << j.dump(1) << '\n'; });
}

json read_tour(const std::string& path) { return parse_tour(read_file(path), path); }

json parse_tour(const std::string& text, const std::string& path) {
  json j = parse_json(text, path);
  if (!j.is_object() || !j.contains("format") || j["format"] != "vpbench-tour/1")
    throw InputError(path, "format", "not a vpbench-tour/1 file");
  for (const char* k : {"instance", "instance_fingerprint", "tours", "total_length", "max_length", "unreachable"})
    if (!j.contains(k)) throw InputError(path, k, std::string("missing \"") + k + "\"");
  auto distance = [](const json& v) { return v.is_number() && std::isfinite(v.get<double>()) && v.get<double>() >= 0; };
  if (!j["instance_fingerprint"].is_string()) throw InputError(path, "instance_fingerprint", "expected a string");
  for (const char* k : {"total_length", "max_length"})
    if (!distance(j[k])) throw InputError(path, k, "expected a finite distance >= 0");
  if (!j["unreachable"].is_array()) throw InputError(path, "unreachable", "expected an array");
  if (!j["tours"].is_array()) throw InputError(path, "tours", "expected an array");
  for (std::size_t r = 0; r < j["tours"].size(); ++r) {
    const json& t = j["tours"][r];
    std::string w = fmt::format("tours[{}]", r);
    if (!t.is_object() || !t.contains("views") || !t["views"].is_array() || !t.contains("arrival") ||
        !t["arrival"].is_array() || t["views"].size() != t["arrival"].size() || !t.contains("length") ||
        !distance(t["length"]))
      throw InputError(path, w, "needs views, arrival (same length) and a finite length >= 0");
    for (std::size_t k = 0; k < t["views"].size(); ++k)
      if (!t["views"][k].is_number_integer() || !distance(t["arrival"][k]))
        throw InputError(path, fmt::format("{}.views[{}]", w, k), "expected a view id and its arrival distance");
    // A robot reaches its views in order along one path: arrival distances
    // never decrease and none lies beyond the tour's length.
    const double length = t["length"].get<double>();
    for (std::size_t k = 0; k < t["arrival"].size(); ++k) {
      const double at = t["arrival"][k].get<double>();
      if (k > 0 && at < t["arrival"][k - 1].get<double>())
        throw InputError(path, fmt::format("{}.arrival[{}]", w, k),
                         fmt::format("{} is before the previous view's arrival {} (arrivals never decrease)", at,
                                     t["arrival"][k - 1].get<double>()));
      if (at > length * (1 + 1e-9) + 1e-9)
        throw InputError(path, fmt::format("{}.arrival[{}]", w, k),
                         fmt::format("{} is beyond the tour's length {}", at, length));
    }
  }
  return j;
}

Evaluation evaluate_tour(const Instance& inst, const json& tour, const EvalOptions& opt, const std::string& tour_file) {
  if (tour["instance_fingerprint"] != inst.fingerprint())
    throw InputError(tour_file, "instance_fingerprint",
                     fmt::format("the tour belongs to instance {}, not to {}",
                                 tour["instance_fingerprint"].get<std::string>(), inst.fingerprint()));
  struct Event {
    double distance;
    int robot;
    std::size_t order;
    std::int64_t view;
  };
  std::vector<Event> ev;
  std::vector<double> lengths;
  std::vector<std::size_t> visits;
  for (std::size_t r = 0; r < tour["tours"].size(); ++r) {
    const json& t = tour["tours"][r];
    lengths.push_back(t["length"].get<double>());
    visits.push_back(t["views"].size());
    for (std::size_t k = 0; k < t["views"].size(); ++k) {
      auto v = t["views"][k].get<std::int64_t>();
      if (v < 0 || static_cast<std::size_t>(v) >= inst.num_views())
        throw InputError(tour_file, fmt::format("tours[{}].views[{}]", r, k),
                         fmt::format("view {} out of range (the instance has {} views)", v, inst.num_views()));
      ev.push_back({t["arrival"][k].get<double>(), static_cast<int>(r), k, v});
    }
    // The end of the tour (a return to the start, or the last view).
    ev.push_back({lengths.back(), static_cast<int>(r), t["views"].size(), -1});
  }
  std::sort(ev.begin(), ev.end(), [](const Event& a, const Event& b) {
    return std::tie(a.distance, a.robot, a.order) < std::tie(b.distance, b.robot, b.order);
  });
  const double coverable = inst.coverable_weight();
  std::vector<std::uint8_t> covered(inst.num_faces(), 0);
  double weight = 0;
  Evaluation out;
  out.curve.push_back({0, 0, 0, -1, -1, 0});
  auto total_at = [&](double dpar) {
    double s = 0;
    for (double l : lengths) s += std::min(l, dpar);
    return s;
  };
  std::vector<std::size_t> seen_views(lengths.size(), 0);
  for (const Event& e : ev) {
    if (e.view >= 0) {
      for (FaceId f : inst.faces_of(ViewId(static_cast<std::int32_t>(e.view))))
        if (!covered[f.index()]) {
          covered[f.index()] = 1;
          weight += inst.face_weight[f.index()];
        }
      ++seen_views[static_cast<std::size_t>(e.robot)];
    }
    double t = e.distance / opt.speed + opt.dwell * static_cast<double>(seen_views[static_cast<std::size_t>(e.robot)]);
    out.curve.push_back({e.distance, total_at(e.distance), t, e.robot, e.view, coverable > 0 ? weight / coverable : 0});
  }
  auto reach = [&](double frac) -> json {
    for (const auto& p : out.curve)
      if (p.coverage >= frac * (1 - 1e-9)) return p.distance;
    return nullptr;
  };
  double time_total = 0;
  for (std::size_t r = 0; r < lengths.size(); ++r)
    time_total = std::max(time_total, lengths[r] / opt.speed + opt.dwell * static_cast<double>(visits[r]));
  const double mpu = opt.metres_per_unit;
  json s = {{"views", std::accumulate(visits.begin(), visits.end(), std::size_t{0})},
            {"robots", lengths.size()},
            {"unreachable", tour["unreachable"].size()},
            {"total_length", tour["total_length"]},
            {"max_length", tour["max_length"]},
            {"metres_per_unit", mpu},
            {"total_length_m", tour["total_length"].get<double>() * mpu},
            {"max_length_m", tour["max_length"].get<double>() * mpu},
            {"distance_to_50", reach(0.5)},
            {"distance_to_90", reach(0.9)},
            {"distance_to_99", reach(0.99)},
            {"final_coverage", out.curve.back().coverage},
            {"speed", opt.speed},
            {"dwell_s", opt.dwell},
            {"time_total_s", time_total}};
  if (opt.budget >= 0) {
    double units = opt.budget / mpu, cov = 0;
    for (const auto& p : out.curve)
      if (p.distance <= units + 1e-12) cov = p.coverage;
    s["budget_m"] = opt.budget;
    s["coverage_within_budget"] = cov;
  }
  out.summary = s;
  return out;
}

}  // namespace vp
