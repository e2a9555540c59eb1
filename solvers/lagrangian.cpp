// Lagrangian heuristic in the outline of Caprara, Fischetti & Toth, "A heuristic
// method for the set covering problem", Oper. Res. 47(5), 1999 (CFT):
// subgradient optimisation of the Lagrangian relaxation (lower bound),
// Lagrangian-cost greedy on the multipliers met (upper bound), redundancy
// removal, and column fixing to search around the best solution; anytime.
//
// Written for partial cover (rcc <= 1) with covered-face variables y:
//   min c^T x  s.t.  y_i <= sum_{j ∋ i} x_j (multiplier u_i >= 0),
//                    sum_i a_i y_i >= R,  0 <= y <= 1,  x in {0,1}
//   L(u) = sum_j min(0, c_j - sum_{i in S_j} u_i) + min { u^T y : a^T y >= R, 0 <= y <= 1 }
// The inner y-problem is a fractional knapsack (fill rows by u_i / a_i
// ascending). With R = all coverable weight every y_i = 1 and L(u) is the
// classical bound sum_i u_i + sum_j min(0, c_j(u)).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "solvers/coverage.hpp"
#include "solvers/solvers.hpp"

namespace vp {

namespace {

struct LagrangianState {
  const Instance& inst;
  double required;
  std::vector<std::int32_t> rows;  // coverable faces
  std::vector<double> u;           // multipliers, by face id

  // Evaluates L(u); fills the subgradient s (by face) and returns the bound.
  double evaluate(std::vector<double>& s, std::vector<char>& x) const {
    const std::size_t n = inst.num_views();
    double lb = 0;
    x.assign(n, 0);
    std::fill(s.begin(), s.end(), 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      double red = inst.view_cost[j];
      for (FaceId f : inst.faces_of(ViewId(static_cast<std::int32_t>(j)))) red -= u[f.index()];
      if (red < 0) {
        lb += red;
        x[j] = 1;
        for (FaceId f : inst.faces_of(ViewId(static_cast<std::int32_t>(j)))) s[f.index()] -= 1.0;
      }
    }
    // Fractional knapsack for y: cheapest u_i per unit weight first.
    std::vector<std::int32_t> order = rows;
    std::sort(order.begin(), order.end(), [&](auto a, auto b) {
      double ra = u[a] / inst.face_weight[a], rb = u[b] / inst.face_weight[b];
      return ra != rb ? ra < rb : a < b;
    });
    double need = required;
    for (auto i : order) {
      if (need <= 0) break;
      double w = inst.face_weight[i];
      double y = w <= need ? 1.0 : need / w;
      need -= w * y;
      lb += u[i] * y;
      s[i] += y;
    }
    return lb;
  }
};

// CFT's Lagrangian-cost greedy from a partial state: gamma_j = c_j minus the
// multipliers of j's uncovered rows, mu_j = j's uncovered weight; take the view
// minimising gamma_j / mu_j (gamma_j > 0) or gamma_j * mu_j (gamma_j <= 0).
void lagrangian_greedy(const Instance& inst, const std::vector<double>& u, double required, CoverState& s) {
  const std::size_t n = inst.num_views();
  std::vector<double> gamma(n), mu(n, 0.0);
  for (std::size_t j = 0; j < n; ++j) {
    double g = inst.view_cost[j], m = 0;
    for (FaceId f : inst.faces_of(ViewId(static_cast<std::int32_t>(j))))
      if (s.count(f) == 0) {
        g -= u[f.index()];
        m += inst.face_weight[f.index()];
      }
    gamma[j] = g;
    mu[j] = m;
  }
  while (s.covered() < required) {
    std::int32_t best = -1;
    double best_score = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < n; ++j) {
      if (s.selected(ViewId(static_cast<std::int32_t>(j))) || !(mu[j] > 1e-12)) continue;
      double sc = gamma[j] > 0 ? gamma[j] / mu[j] : gamma[j] * mu[j];
      if (sc < best_score) {
        best_score = sc;
        best = static_cast<std::int32_t>(j);
      }
    }
    if (best < 0) return;
    for (FaceId f : inst.faces_of(ViewId(best)))
      if (s.count(f) == 0)
        for (ViewId w : inst.views_of(f)) {
          gamma[w.index()] += u[f.index()];
          mu[w.index()] -= inst.face_weight[f.index()];
        }
    s.select(ViewId(best));
  }
}

class Lagrangian final : public Solver {
 public:
  SolverResult solve(const Problem& p, const ParamSet& params, const Termination& term, Progress& progress) override {
    const Instance& inst = p.inst;
    const std::size_t m = inst.num_faces(), n = inst.num_views();
    SolverResult r;
    LagrangianState st{inst, p.required, {}, std::vector<double>(m, 0.0)};
    for (std::size_t i = 0; i < m; ++i)
      if (inst.coverable(FaceId(static_cast<std::int32_t>(i)))) st.rows.push_back(static_cast<std::int32_t>(i));
    // Initial multipliers (CFT): u_i = min over views covering i of c_j / |S_j|.
    for (auto i : st.rows) {
      double v = std::numeric_limits<double>::infinity();
      for (ViewId w : inst.views_of(FaceId(i)))
        v = std::min(v, inst.view_cost[w.index()] / static_cast<double>(inst.faces_of(w).size()));
      st.u[i] = v;
    }
    CoverState s(inst);
    if (!pruned_greedy(p, s, progress)) return infeasible(std::move(r));
    std::vector<ViewId> best = s.order();
    double ub = s.cost();
    const bool integral = integral_costs(inst);
    auto tighten = [&](double b) { return integral ? std::ceil(b - 1e-6) : b; };

    std::vector<double> sub(m), best_u = st.u;
    std::vector<char> x;
    double lb = 0, step = params.get_real("step");
    const int period = static_cast<int>(params.get_int("heuristic_period"));
    std::mt19937_64 rng(p.seed);
    std::int64_t it = 0;
    double best_local = -std::numeric_limits<double>::infinity();
    int since = 0;
    // Phase 1: subgradient optimisation of L(u) on the whole problem (the only
    // phase whose bound is valid), with the Lagrangian greedy every `period`.
    while (!term.done(it, ub) && step > 1e-4 && lb < ub - 1e-9) {
      progress.heartbeat(fmt::format("subgradient it {}", it));
      double val = st.evaluate(sub, x);
      if (val > lb) {
        lb = val;
        best_u = st.u;
        progress.bound(tighten(lb), fmt::format("subgradient it {}", it));
      }
      if (tighten(lb) >= ub - 1e-9) break;
      if (val > best_local + 1e-9) {
        best_local = val;
        since = 0;
      } else if (++since >= 20) {  // CFT: halve the step after 20 iterations without progress
        step *= 0.5;
        since = 0;
      }
      double norm = 0;
      for (auto i : st.rows) norm += sub[i] * sub[i];
      if (norm <= 1e-18) break;  // u is optimal: the subgradient vanishes
      double t = step * (ub - val) / norm;
      for (auto i : st.rows) st.u[i] = std::max(0.0, st.u[i] + t * sub[i]);
      if (it % period == 0) {
        s.clear();
        lagrangian_greedy(inst, st.u, p.required, s);
        remove_redundant(s, p.required);
        if (s.covered() >= p.required && s.cost() < ub) {
          ub = s.cost();
          best = s.order();
          progress.improved(ub, fmt::format("lagrangian greedy it {}", it));
        }
      }
      ++it;
    }
    // Phase 2 (CFT column fixing): fix the best solution's views of lowest
    // Lagrangian cost until a fraction pi of the target is covered, complete with
    // the Lagrangian greedy on the residual, keep improvements; pi grows, and
    // restarts from a random fraction when it saturates.
    double pi = 0.3;
    std::vector<double> red(n);
    for (std::size_t j = 0; j < n; ++j) {
      red[j] = inst.view_cost[j];
      for (FaceId f : inst.faces_of(ViewId(static_cast<std::int32_t>(j)))) red[j] -= best_u[f.index()];
    }
    while (!term.done(it, ub) && tighten(lb) < ub - 1e-9) {
      progress.heartbeat(fmt::format("column fixing it {}", it));
      std::vector<ViewId> fix = best;
      std::stable_sort(fix.begin(), fix.end(), [&](ViewId a, ViewId b) { return red[a.index()] < red[b.index()]; });
      s.clear();
      for (ViewId v : fix) {
        if (s.covered() >= pi * p.required) break;
        // A random skip keeps repeated fixings from being identical.
        if ((rng() >> 11) * 0x1.0p-53 < 0.1) continue;
        s.select(v);
      }
      std::vector<double> u2 = best_u;
      for (std::size_t i = 0; i < m; ++i)
        if (s.count(FaceId(static_cast<std::int32_t>(i))) > 0) u2[i] = 0;
      lagrangian_greedy(inst, u2, p.required, s);
      remove_redundant(s, p.required);
      improve_swaps(s, p.required, [&] { return term.stop(); });
      if (s.covered() >= p.required && s.cost() < ub - 1e-9) {
        ub = s.cost();
        best = s.order();
        progress.improved(ub, fmt::format("fixing pi={:.2f}", pi));
      }
      pi = pi * 1.2 > 0.9 ? 0.3 : pi * 1.2;
      ++it;
    }
    r.selected = best;
    r.lower_bound = std::min(tighten(lb), ub);
    r.multipliers = best_u;
    r.status = tighten(lb) >= ub - 1e-9 ? SolveStatus::Optimal
               : term.timed_out()       ? SolveStatus::TimeLimit
                                        : SolveStatus::Feasible;
    r.extra["iterations"] = it;
    return r;
  }
};
}  // namespace

SolverEntry lagrangian_entry() {
  SolverInfo info{"lagrangian",
                  "subgradient optimisation of the Lagrangian relaxation (lower bound), Lagrangian-cost greedy, "
                  "column fixing and redundancy removal; anytime until the time or iteration limit",
                  "Caprara, Fischetti & Toth 1999 (outline)",
                  {{"step", ParamType::Real, "0.1", 1e-4, 2, "initial subgradient step factor (CFT lambda)"},
                   {"heuristic_period", ParamType::Int, "5", 1, 1000, "subgradient iterations between greedy calls"}},
                  {.lower_bound = true, .anytime = true, .stochastic = true, .reduces = true}};
  return {info, [] { return std::make_unique<Lagrangian>(); }};
}

}  // namespace vp
