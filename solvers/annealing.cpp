// Simulated annealing over view subsets, in the spirit of Tarbox & Gottschlich,
// "Planning for complete sensor coverage in inspection", CVIU 61(1), 1995 (cited
// by Kaba et al.): energy = cost + rho * (uncovered part of the target weight),
// moves add / remove / swap, where a swap replaces a selected view by one that
// shares a face with it (co-visibility, found through the face -> views index),
// Metropolis acceptance, geometric cooling, restarts from the best feasible
// state. The best feasible subset met is pruned and returned.
#include <fmt/format.h>

#include <cmath>
#include <random>

#include "solvers/coverage.hpp"
#include "solvers/solvers.hpp"

namespace vp {

namespace {
class Annealing final : public Solver {
 public:
  SolverResult solve(const Problem& p, const ParamSet& params, const Termination& term, Progress& progress) override {
    const Instance& inst = p.inst;
    const std::size_t n = inst.num_views();
    SolverResult r;
    CoverState s(inst);
    if (!pruned_greedy(p, s, progress)) return infeasible(std::move(r));
    std::vector<ViewId> best = s.order();
    double best_cost = s.cost();

    // rho: covering all of the target with the cheapest cost per weight must
    // never look worse than leaving it uncovered.
    double max_ratio = 0;
    for (std::size_t j = 0; j < n; ++j) {
      double w = 0;
      for (FaceId f : inst.faces_of(ViewId(static_cast<std::int32_t>(j)))) w += inst.face_weight[f.index()];
      if (w > 0) max_ratio = std::max(max_ratio, inst.view_cost[j] / w);
    }
    const double rho = 2.0 * max_ratio * params.get_real("penalty");
    auto energy = [&](const CoverState& st) { return st.cost() + rho * std::max(0.0, p.required - st.covered()); };
    std::mt19937_64 rng(p.seed);
    auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
    const double t0 = params.get_real("t0") * best_cost / std::max<std::size_t>(1, best.size());
    const double alpha = params.get_real("cooling");
    const std::int64_t per_temp = params.get_int("moves_per_temperature");
    double temp = t0;
    double e = energy(s);
    std::int64_t it = 0;
    int restarts = 0;
    while (!term.done(it, best_cost)) {
      progress.heartbeat(fmt::format("annealing step {}", it));
      for (std::int64_t k = 0; k < per_temp; ++k, ++it) {
        const auto& sel = s.order();
        double u = uniform();
        ViewId added(-1), removed(-1);
        if (u < 1.0 / 3 || sel.empty()) {
          added = ViewId(static_cast<std::int32_t>(rng() % n));
          if (s.selected(added)) continue;
          s.select(added);
        } else if (u < 2.0 / 3) {
          removed = sel[rng() % sel.size()];
          s.deselect(removed);
        } else {
          removed = sel[rng() % sel.size()];
          auto faces = inst.faces_of(removed);
          if (faces.empty()) continue;
          auto views = inst.views_of(faces[rng() % faces.size()]);
          added = views[rng() % views.size()];
          if (s.selected(added)) continue;
          s.deselect(removed);
          s.select(added);
        }
        double e2 = energy(s);
        if (e2 <= e || uniform() < std::exp((e - e2) / temp)) {
          e = e2;
          if (s.covered() >= p.required && s.cost() < best_cost - 1e-9) {
            CoverState copy = s;
            remove_redundant(copy, p.required);
            best_cost = copy.cost();
            best = copy.order();
            progress.improved(best_cost, fmt::format("annealing T={:.3g}", temp));
          }
        } else {  // undo
          if (added.value() >= 0) s.deselect(added);
          if (removed.value() >= 0) s.select(removed);
        }
      }
      temp *= alpha;
      if (temp < 1e-3 * t0) {  // restart from the best feasible state
        temp = t0;
        s.clear();
        for (ViewId v : best) s.select(v);
        e = energy(s);
        ++restarts;
      }
    }
    r.selected = best;
    r.status = term.timed_out() ? SolveStatus::TimeLimit : SolveStatus::Feasible;
    r.extra["iterations"] = it;
    r.extra["restarts"] = restarts;
    return r;
  }
};
}  // namespace

SolverEntry annealing_entry() {
  SolverInfo info{"annealing",
                  "simulated annealing over view subsets: add / remove / co-visible swap moves, penalty on uncovered "
                  "target weight, geometric cooling, restarts from the best; anytime until the time or iteration limit",
                  "Tarbox & Gottschlich 1995 (in the spirit of); Kirkpatrick et al. 1983",
                  {{"t0", ParamType::Real, "0.5", 1e-6, 1e6, "initial temperature, in units of the mean view cost"},
                   {"cooling", ParamType::Real, "0.95", 0.5, 0.99999, "geometric cooling factor"},
                   {"moves_per_temperature", ParamType::Int, "200", 1, 1e9, "moves between temperature steps"},
                   {"penalty", ParamType::Real, "1", 0.01, 1e6, "multiplier of the uncovered-weight penalty"}},
                  {.anytime = true, .stochastic = true, .reduces = true}};
  return {info, [] { return std::make_unique<Annealing>(); }};
}

}  // namespace vp
