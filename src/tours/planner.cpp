#include "tours/planner.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>

#include "core/error.hpp"

namespace vp {

namespace ob = ompl::base;
namespace og = ompl::geometric;

TourSpace parse_tour_space(const std::string& s) {
  if (s == "aerial") return TourSpace::Aerial;
  if (s == "ground") return TourSpace::Ground;
  throw InputError("", "--space", "unknown space \"" + s + "\" (aerial or ground)");
}

std::string to_string(TourSpace s) { return s == TourSpace::Aerial ? "aerial" : "ground"; }

struct PathPlanner::Impl {
  const RayScene* scene;
  PlannerSettings set;
  std::shared_ptr<const NavMap> nav;
  ob::StateSpacePtr space;
  ob::SpaceInformationPtr si;
  std::shared_ptr<og::PRM> roadmap;  // prm / prmstar
  ob::PlannerPtr tree;               // rrtconnect / rrtstar
  // The roadmap as a graph (refreshed after each growth).
  std::vector<const ob::State*> vertices;
  std::vector<std::vector<std::pair<std::size_t, double>>> adj;
  int rounds_grown = 0;

  Impl(const RayScene* sc, const PlannerSettings& s) : scene(sc), set(s) {}

  bool ground() const { return set.space == TourSpace::Ground; }

  Vec3 point(const ob::State* s) const {
    if (ground()) {
      const auto* st = s->as<ob::SE2StateSpace::StateType>();
      return Vec3(st->getX(), st->getY(), nav->floor());
    }
    const auto* st = s->as<ob::RealVectorStateSpace::StateType>();
    return Vec3(st->values[0], st->values[1], st->values[2]);
  }

  void set_state(ob::State* s, const Vec3& p) const {
    if (ground()) {
      auto* st = s->as<ob::SE2StateSpace::StateType>();
      st->setXY(p.x(), p.y());
      st->setYaw(0);
    } else {
      auto* st = s->as<ob::RealVectorStateSpace::StateType>();
      st->values[0] = p.x();
      st->values[1] = p.y();
      st->values[2] = p.z();
    }
  }

  double dist(const Vec3& a, const Vec3& b) const {
    return ground() ? std::hypot(a.x() - b.x(), a.y() - b.y()) : (a - b).norm();
  }

  bool valid_point(const Vec3& p) const {
    if (ground()) return nav->free(p.x(), p.y());
    for (int k = 0; k < 3; ++k)
      if (p[k] < set.bounds.lo[k] || p[k] > set.bounds.hi[k]) return false;
    if (scene->distance_to_surface(p, set.safety_radius) < set.safety_radius) return false;
    return !(scene->closed() && scene->inside(p));
  }

  void refresh_graph() {
    ob::PlannerData pd(si);
    roadmap->getPlannerData(pd);
    vertices.assign(pd.numVertices(), nullptr);
    adj.assign(pd.numVertices(), {});
    for (unsigned i = 0; i < pd.numVertices(); ++i) vertices[i] = pd.getVertex(i).getState();
    for (unsigned i = 0; i < pd.numVertices(); ++i) {
      std::vector<unsigned> e;
      pd.getEdges(i, e);
      for (unsigned j : e) {
        double w = dist(point(vertices[i]), point(vertices[j]));
        adj[i].push_back({j, w});
        adj[j].push_back({i, w});
      }
    }
  }

  void grow() {
    std::size_t count = 0;
    const std::size_t n = set.roadmap_samples;
    roadmap->growRoadmap(ob::PlannerTerminationCondition([&count, n] { return ++count > n; }));
    ++rounds_grown;
    refresh_graph();
  }

  // Roadmap vertices a free straight motion joins to p (nearest first).
  std::vector<std::pair<std::size_t, double>> attach(const ob::State* s, const Vec3& p) const {
    std::vector<std::pair<double, std::size_t>> near;
    for (std::size_t i = 0; i < vertices.size(); ++i) near.push_back({dist(p, point(vertices[i])), i});
    std::size_t k = std::min<std::size_t>(near.size(), 30);
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end());
    std::vector<std::pair<std::size_t, double>> out;
    for (std::size_t q = 0; q < k && out.size() < 8; ++q)
      if (si->checkMotion(s, vertices[near[q].second])) out.push_back({near[q].second, near[q].first});
    return out;
  }

  std::vector<const ob::State*> search(const ob::State* a, const Vec3& pa, const ob::State* b, const Vec3& pb) const {
    auto sa = attach(a, pa), sb = attach(b, pb);
    if (sa.empty() || sb.empty()) return {};
    const std::size_t n = vertices.size();
    std::vector<double> d(n, std::numeric_limits<double>::infinity());
    std::vector<std::ptrdiff_t> prev(n, -1);
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
    for (auto [v, w] : sa) {
      d[v] = w;
      pq.push({w, v});
    }
    std::vector<double> to_goal(n, std::numeric_limits<double>::infinity());
    for (auto [v, w] : sb) to_goal[v] = w;
    double best = std::numeric_limits<double>::infinity();
    std::ptrdiff_t best_v = -1;
    while (!pq.empty()) {
      auto [dv, v] = pq.top();
      pq.pop();
      if (dv > d[v] || dv >= best) continue;
      if (dv + to_goal[v] < best) {
        best = dv + to_goal[v];
        best_v = static_cast<std::ptrdiff_t>(v);
      }
      for (auto [u, w] : adj[v])
        if (dv + w < d[u]) {
          d[u] = dv + w;
          prev[u] = static_cast<std::ptrdiff_t>(v);
          pq.push({d[u], u});
        }
    }
    if (best_v < 0) return {};
    std::vector<const ob::State*> chain{b};
    for (std::ptrdiff_t v = best_v; v >= 0; v = prev[static_cast<std::size_t>(v)])
      chain.push_back(vertices[static_cast<std::size_t>(v)]);
    chain.push_back(a);
    std::reverse(chain.begin(), chain.end());
    return chain;
  }
};

PathPlanner::PathPlanner(const RayScene& scene, const PlannerSettings& s) : impl_(std::make_unique<Impl>(&scene, s)) {
  if (impl_->ground()) {
    NavMapOptions nav = s.nav;
    nav.robot_radius = s.safety_radius;
    impl_->nav = std::make_shared<NavMap>(scene.mesh(), s.bounds, nav);
  }
  init();
}

PathPlanner::PathPlanner(std::shared_ptr<const NavMap> map, const PlannerSettings& s)
    : impl_(std::make_unique<Impl>(nullptr, s)) {
  if (!impl_->ground()) throw std::invalid_argument("a planner on a navigation map is a ground planner");
  impl_->nav = std::move(map);
  init();
}

void PathPlanner::init() {
  // Re-seeding OMPL's seed generator makes every random generator created
  // from here on (this planner's samplers and simplifier) a function of the
  // seed, so runs in one process do not depend on the runs before them. OMPL
  // warns when the generator was used before; the warning is silenced because
  // everything random in this planner is created after the call.
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(impl_->set.seed == 0 ? 1 : impl_->set.seed);
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  Impl& m = *impl_;
  if (m.set.safety_radius <= 0) throw InputError("", "--safety-radius", "must be > 0");
  if (m.ground()) {
    auto se2 = std::make_shared<ob::SE2StateSpace>();
    ob::RealVectorBounds b(2);
    b.setLow(0, m.set.bounds.lo.x());
    b.setHigh(0, m.set.bounds.hi.x());
    b.setLow(1, m.set.bounds.lo.y());
    b.setHigh(1, m.set.bounds.hi.y());
    se2->setBounds(b);
    m.space = se2;
  } else {
    auto r3 = std::make_shared<ob::RealVectorStateSpace>(3);
    ob::RealVectorBounds b(3);
    for (int k = 0; k < 3; ++k) {
      b.setLow(static_cast<unsigned>(k), m.set.bounds.lo[k]);
      b.setHigh(static_cast<unsigned>(k), m.set.bounds.hi[k]);
    }
    r3->setBounds(b);
    m.space = r3;
  }
  m.si = std::make_shared<ob::SpaceInformation>(m.space);
  Impl* self = impl_.get();
  m.si->setStateValidityChecker([self](const ob::State* st) { return self->valid_point(self->point(st)); });
  // Motions are checked every half safety radius (OMPL takes a fraction of the space's extent).
  double step = (m.ground() ? std::min(0.5 * m.set.safety_radius, 0.5 * m.nav->cell()) : 0.5 * m.set.safety_radius);
  m.si->setStateValidityCheckingResolution(std::clamp(step / m.space->getMaximumExtent(), 1e-6, 0.05));
  m.si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(m.si);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(m.si));
  if (m.set.planner == "prmstar" || m.set.planner == "prm") {
    m.roadmap = m.set.planner == "prmstar" ? std::make_shared<og::PRMstar>(m.si) : std::make_shared<og::PRM>(m.si);
    m.roadmap->setProblemDefinition(pdef);
    m.roadmap->setup();
  } else if (m.set.planner == "rrtconnect") {
    m.tree = std::make_shared<og::RRTConnect>(m.si);
  } else if (m.set.planner == "rrtstar") {
    m.tree = std::make_shared<og::RRTstar>(m.si);
  } else {
    throw InputError("", "--planner", "unknown planner \"" + m.set.planner + "\" (prmstar, prm, rrtconnect, rrtstar)");
  }
}

PathPlanner::~PathPlanner() = default;

bool PathPlanner::valid(const Vec3& p) const { return impl_->valid_point(p); }

bool PathPlanner::motion_valid(const Vec3& a, const Vec3& b) const {
  ob::ScopedState<> sa(impl_->space), sb(impl_->space);
  impl_->set_state(sa.get(), a);
  impl_->set_state(sb.get(), b);
  return impl_->si->checkMotion(sa.get(), sb.get());
}

std::size_t PathPlanner::roadmap_vertices() const { return impl_->vertices.size(); }

const NavMap* PathPlanner::nav_map() const { return impl_->nav.get(); }

PlannedPath PathPlanner::plan(const Vec3& a, const Vec3& b) {
  Impl& m = *impl_;
  PlannedPath out;
  ob::ScopedState<> sa(m.space), sb(m.space);
  m.set_state(sa.get(), a);
  m.set_state(sb.get(), b);
  if (!m.si->isValid(sa.get()) || !m.si->isValid(sb.get())) return out;
  auto as_result = [&](og::PathGeometric& path) {
    // Shortened deterministically (OMPL's seeded RNG), within the query time.
    og::PathSimplifier simp(m.si);
    simp.reduceVertices(path);
    simp.shortcutPath(path);
    out.found = true;
    for (std::size_t k = 0; k < path.getStateCount(); ++k) out.states.push_back(m.point(path.getState(k)));
    out.states.front() = a;
    out.states.back() = b;
    out.length = 0;
    for (std::size_t k = 1; k < out.states.size(); ++k) out.length += m.dist(out.states[k - 1], out.states[k]);
  };
  if (m.si->checkMotion(sa.get(), sb.get())) {
    out.found = out.straight = true;
    out.states = {a, b};
    out.length = m.dist(a, b);
    return out;
  }
  if (m.roadmap) {
    if (m.rounds_grown == 0) m.grow();
    for (;;) {
      auto chain = m.search(sa.get(), a, sb.get(), b);
      if (!chain.empty()) {
        og::PathGeometric path(m.si);
        for (const auto* s : chain) path.append(s);
        as_result(path);
        return out;
      }
      if (m.rounds_grown >= m.set.growth_rounds) return out;
      m.grow();
    }
  }
  m.tree->clear();
  auto pdef = std::make_shared<ob::ProblemDefinition>(m.si);
  pdef->setStartAndGoalStates(sa, sb);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(m.si));
  m.tree->setProblemDefinition(pdef);
  m.tree->setup();
  std::size_t it = 0;
  const std::size_t cap = m.set.tree_iterations;
  const auto t0 = std::chrono::steady_clock::now();
  const double tmax = m.set.query_time;
  m.tree->solve(ob::PlannerTerminationCondition([&] {
    return ++it > cap || std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > tmax;
  }));
  if (pdef->hasExactSolution()) {
    og::PathGeometric path = *pdef->getSolutionPath()->as<og::PathGeometric>();
    as_result(path);
  }
  return out;
}

}  // namespace vp
