// The exact ILP with COIN-OR CBC (branch and cut, with CBC's default cuts and
// heuristics as run by its standalone solver), warm-started from greedy.
//   rcc = 1:  min c^T x  s.t.  sum_{j ∋ i} x_j >= 1 for every coverable face i
//   rcc < 1:  partial cover with covered-face variables y_i in [0, 1]:
//             y_i <= sum_{j ∋ i} x_j,  sum_i a_i y_i >= rcc * A,  x binary
// (y may stay continuous: with x integral, y_i <= 1 is reachable exactly when
// some view covers i.) Status optimal only with CBC's proof; otherwise the best
// solution and CBC's bound.
#include <CbcEventHandler.hpp>
#include <CbcModel.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "solvers/coverage.hpp"
#include "solvers/solvers.hpp"

namespace vp {

namespace {
// CBC's own "-seconds" is only checked between phases; this handler also stops
// it at every node and solution event when the Termination says so (Ctrl-C).
class StopHandler final : public CbcEventHandler {
 public:
  explicit StopHandler(const Termination& t) : term_(&t) {}
  CbcAction event(CbcEvent) override { return term_->stop() ? stop : noAction; }
  CbcEventHandler* clone() const override { return new StopHandler(*this); }

 private:
  const Termination* term_;
};

class IlpCbc final : public Solver {
 public:
  SolverResult solve(const Problem& p, const ParamSet& params, const Termination& term, Progress& progress) override {
    const Instance& inst = p.inst;
    const int n = static_cast<int>(inst.num_views());
    const bool partial = p.rcc < 1.0;
    std::vector<int> faces;  // coverable faces with a row / y variable
    for (std::size_t i = 0; i < inst.num_faces(); ++i)
      if (inst.coverable(FaceId(static_cast<std::int32_t>(i)))) faces.push_back(static_cast<int>(i));
    const int ny = partial ? static_cast<int>(faces.size()) : 0;
    const int ncols = n + ny;

    CoinPackedMatrix m(false, 0, 0);  // row-ordered
    m.setDimensions(0, ncols);
    std::vector<double> rlo, rhi;
    for (std::size_t k = 0; k < faces.size(); ++k) {
      auto vs = inst.views_of(FaceId(faces[k]));
      std::vector<int> idx;
      std::vector<double> val;
      for (ViewId v : vs) {
        idx.push_back(v.value());
        val.push_back(partial ? -1.0 : 1.0);
      }
      if (partial) {
        idx.push_back(n + static_cast<int>(k));
        val.push_back(1.0);
        rlo.push_back(-COIN_DBL_MAX);
        rhi.push_back(0.0);
      } else {
        rlo.push_back(1.0);
        rhi.push_back(COIN_DBL_MAX);
      }
      m.appendRow(static_cast<int>(idx.size()), idx.data(), val.data());
    }
    if (partial) {
      std::vector<int> idx;
      std::vector<double> val;
      for (int k = 0; k < ny; ++k) {
        idx.push_back(n + k);
        val.push_back(inst.face_weight[faces[k]]);
      }
      m.appendRow(ny, idx.data(), val.data());
      rlo.push_back(p.required);
      rhi.push_back(COIN_DBL_MAX);
    }
    std::vector<double> clo(ncols, 0.0), chi(ncols, 1.0), obj(ncols, 0.0);
    for (int j = 0; j < n; ++j) obj[j] = inst.view_cost[j];

    OsiClpSolverInterface solver;
    solver.messageHandler()->setLogLevel(0);
    solver.loadProblem(m, clo.data(), chi.data(), obj.data(), rlo.data(), rhi.data());
    for (int j = 0; j < n; ++j) solver.setInteger(j);

    // Warm start: greedy, pruned.
    CoverState s(inst);
    greedy_order(inst, p.required, s);
    SolverResult r;
    if (s.covered() < p.required) {
      r.status = SolveStatus::Infeasible;
      return r;
    }
    remove_redundant(s, p.required);
    progress.improved(s.cost(), "greedy warm start");
    std::vector<double> start(ncols, 0.0);
    for (ViewId v : s.order()) start[v.index()] = 1.0;
    for (int k = 0; k < ny; ++k) start[n + k] = s.count(FaceId(faces[k])) > 0 ? 1.0 : 0.0;

    CbcModel model(solver);
    CbcMain0(model);
    StopHandler handler(term);
    model.passInEventHandler(&handler);
    model.setLogLevel(0);
    model.messageHandler()->setLogLevel(0);
    model.setBestSolution(start.data(), ncols, s.cost(), true);
    std::string seconds = fmt::format("{}", std::max(0.01, term.remaining()));
    std::string seed = fmt::format("{}", static_cast<int>(p.seed % 1000000));
    std::string threads = fmt::format("{}", params.get_int("threads"));
    model.solver()->messageHandler()->setLogLevel(0);
    if (auto* clp = dynamic_cast<OsiClpSolverInterface*>(model.solver())) clp->getModelPtr()->setLogLevel(0);
    std::string log = fmt::format("{}", params.get_int("log"));
    const char* argv[] = {"vpbench-cbc", "-log", log.c_str(), "-slog", log.c_str(), "-seconds", seconds.c_str(), "-randomCbcSeed", seed.c_str(),
                          "-threads", threads.c_str(), "-solve", "-quit"};
    CbcMain1(static_cast<int>(std::size(argv)), argv, model);

    const double* best = model.bestSolution();
    std::vector<ViewId> chosen;
    if (best) {
      for (int j = 0; j < n; ++j)
        if (best[j] > 0.5) chosen.push_back(ViewId(j));
    }
    double bound = model.getBestPossibleObjValue();
    if (p.unit_costs || std::all_of(inst.view_cost.begin(), inst.view_cost.end(),
                                    [](double c) { return c == std::floor(c); }))
      bound = std::ceil(bound - 1e-6);  // integral objective
    // Keep the better of CBC's incumbent and the warm start (CBC may return
    // none when stopped before it accepted one).
    CoverState check(inst);
    for (ViewId v : chosen) check.select(v);
    if (chosen.empty() || check.covered() < p.required || check.cost() > s.cost()) {
      chosen = s.order();
    } else {
      // Selection order: the order greedy would pick them (for tours and plots).
      CoverState ord(inst);
      std::vector<ViewId> left = chosen, out;
      while (!left.empty()) {
        auto it = std::max_element(left.begin(), left.end(), [&](ViewId a, ViewId b) {
          double ga = ord.gain(a) / inst.view_cost[a.index()], gb = ord.gain(b) / inst.view_cost[b.index()];
          return ga < gb || (ga == gb && a > b);
        });
        ord.select(*it);
        out.push_back(*it);
        left.erase(it);
      }
      chosen = out;
    }
    double cost = 0;
    for (ViewId v : chosen) cost += inst.view_cost[v.index()];
    bound = std::min(bound, cost);
    progress.improved(cost, "cbc");
    progress.bound(bound, "cbc bound");
    r.selected = chosen;
    r.lower_bound = bound;
    bool proven = model.isProvenOptimal() || cost <= bound + 1e-9;
    r.status = proven ? SolveStatus::Optimal : SolveStatus::TimeLimit;
    r.extra["cbc_nodes"] = model.getNodeCount();
    return r;
  }
};
}  // namespace

SolverEntry ilp_cbc_entry() {
  SolverInfo info{"ilp-cbc",
                  "exact integer program (partial-cover form for rcc < 1) by COIN-OR CBC branch and cut, warm-started "
                  "from greedy; optimal only with a proof",
                  "COIN-OR CBC (Forrest et al.); standard set-cover ILP",
                  {{"threads", ParamType::Int, "1", 1, 64, "CBC threads"},
                   {"log", ParamType::Int, "0", 0, 3, "CBC log level (0 = silent)"}},
                  {true, true, true, false, true}};
  return {info, [] { return std::make_unique<IlpCbc>(); }};
}

}  // namespace vp
