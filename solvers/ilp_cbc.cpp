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
#include <functional>
#include <sstream>
#include <string>

#include "solvers/child.hpp"
#include "solvers/coverage.hpp"
#include "solvers/solvers.hpp"

namespace vp {

namespace {
// CBC's own "-seconds" is checked only between phases: on large models its
// root node alone can run for minutes past the limit. So CBC runs in a forked
// child process that streams every new incumbent and bound through a pipe; the
// parent reads them until the deadline and then ends the child. A crash inside
// CBC costs the run its proof, never the process.
class ReportHandler final : public CbcEventHandler {
 public:
  using Send = std::function<void(const std::string&)>;
  ReportHandler(const Send& send, int n) : send_(&send), n_(n) {}
  CbcAction event(CbcEvent e) override {
    if (e == solution || e == heuristicSolution) send_incumbent(*model_);
    if (e == node) {
      double b = model_->getBestPossibleObjValue();
      if (b > last_bound_ + 1e-9) {
        last_bound_ = b;
        (*send_)(fmt::format("B {}\n", b));
      }
    }
    return noAction;
  }
  CbcEventHandler* clone() const override { return new ReportHandler(*this); }
  void send_incumbent(CbcModel& model) const {
    const double* x = model.bestSolution();
    if (!x) return;
    std::string line = fmt::format("S {}", model.getObjValue());
    for (int j = 0; j < n_; ++j)
      if (x[j] > 0.5) line += fmt::format(" {}", j);
    (*send_)(line + "\n");
  }

 private:
  const Send* send_;
  int n_;
  double last_bound_ = -1e300;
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

    // Row-ordered CSR arrays, handed to CoinPackedMatrix in one call
    // (appending rows one by one is quadratic in CoinUtils).
    std::vector<double> rlo, rhi, elem;
    std::vector<int> ind, len;
    std::vector<CoinBigIndex> starts;
    for (std::size_t k = 0; k < faces.size(); ++k) {
      starts.push_back(static_cast<CoinBigIndex>(ind.size()));
      for (ViewId v : inst.views_of(FaceId(faces[k]))) {
        ind.push_back(v.value());
        elem.push_back(partial ? -1.0 : 1.0);
      }
      if (partial) {
        ind.push_back(n + static_cast<int>(k));
        elem.push_back(1.0);
        rlo.push_back(-COIN_DBL_MAX);
        rhi.push_back(0.0);
      } else {
        rlo.push_back(1.0);
        rhi.push_back(COIN_DBL_MAX);
      }
      len.push_back(static_cast<int>(ind.size() - starts.back()));
    }
    if (partial) {
      starts.push_back(static_cast<CoinBigIndex>(ind.size()));
      for (int k = 0; k < ny; ++k) {
        ind.push_back(n + k);
        elem.push_back(inst.face_weight[faces[k]]);
      }
      len.push_back(ny);
      rlo.push_back(p.required);
      rhi.push_back(COIN_DBL_MAX);
    }
    CoinPackedMatrix m(false, ncols, static_cast<int>(starts.size()), static_cast<CoinBigIndex>(ind.size()),
                       elem.data(), ind.data(), starts.data(), len.data());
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

    const double budget = std::max(0.01, term.remaining());
    // The child gets its budget plus a small grace for its final report.
    ChildResult out = run_in_child(term, term.time_limit() + 0.2, [&](const ReportHandler::Send& send) {
      CbcModel model(solver);
      CbcMain0(model);
      model.setLogLevel(0);
      model.messageHandler()->setLogLevel(0);
      model.solver()->messageHandler()->setLogLevel(0);
      if (auto* clp = dynamic_cast<OsiClpSolverInterface*>(model.solver())) clp->getModelPtr()->setLogLevel(0);
      model.setBestSolution(start.data(), ncols, s.cost(), true);
      ReportHandler handler(send, n);
      model.passInEventHandler(&handler);
      std::string log = fmt::format("{}", params.get_int("log"));
      std::string seconds = fmt::format("{}", budget);
      std::string seed = fmt::format("{}", static_cast<int>(p.seed % 1000000));
      std::string threads = fmt::format("{}", params.get_int("threads"));
      const char* argv[] = {"vpbench-cbc", "-log", log.c_str(), "-slog", log.c_str(), "-seconds", seconds.c_str(),
                            "-randomCbcSeed", seed.c_str(), "-threads", threads.c_str(), "-solve", "-quit"};
      // The LP relaxation first: its value is a valid bound even when the
      // deadline comes before CBC's root cuts report one (large partial-cover
      // models); CBC then starts from this basis.
      model.solver()->initialSolve();
      if (model.solver()->isProvenOptimal()) send(fmt::format("B {}\n", model.solver()->getObjValue()));
      CbcMain1(static_cast<int>(std::size(argv)), argv, model);
      handler.send_incumbent(model);
      send(fmt::format("B {}\nF {} {}\n", model.getBestPossibleObjValue(), model.isProvenOptimal() ? 1 : 0,
                       model.getNodeCount()));
    });
    // The report: incumbents (S cost views...), bounds (B b), the end (F proven nodes);
    // a line cut off by the deadline is ignored.
    std::vector<ViewId> chosen;
    double bound = -1e300;
    bool proven = false;
    long long nodes = 0;
    std::istringstream lines(out.output);
    for (std::string line; std::getline(lines, line);) {
      if (lines.eof()) break;  // no newline: incomplete
      std::istringstream in(line);
      char tag = 0;
      in >> tag;
      if (tag == 'S') {
        double obj;
        in >> obj;
        std::vector<ViewId> cand;
        int j;
        while (in >> j) cand.push_back(ViewId(j));
        chosen = std::move(cand);
      } else if (tag == 'B') {
        double b;
        if (in >> b) bound = std::max(bound, b);
      } else if (tag == 'F') {
        int pr = 0;
        in >> pr >> nodes;
        proven = pr == 1;
      }
    }
    // With positive costs and rcc > 0 the optimum is positive: a bound <= 0
    // means CBC reported none before the deadline (its root LP unfinished on
    // large partial-cover models). Then there is no bound, rather than a
    // vacuous 0.
    const bool have_bound = bound > 0;
    if (have_bound && integral_costs(inst)) bound = std::ceil(bound - 1e-6);  // integral objective
    // Keep the better of CBC's incumbent and the warm start (CBC may return
    // none when stopped before it accepted one).
    CoverState check(inst);
    for (ViewId v : chosen) check.select(v);
    if (chosen.empty() || check.covered() < p.required || check.cost() > s.cost()) {
      chosen = s.order();
    } else {
      chosen = greedy_ordering(inst, chosen);  // selection order for tours and plots
    }
    double cost = 0;
    for (ViewId v : chosen) cost += inst.view_cost[v.index()];
    progress.improved(cost, "cbc");
    r.selected = chosen;
    if (have_bound) {
      bound = std::min(bound, cost);
      progress.bound(bound, "cbc bound");
      r.lower_bound = bound;
      proven = proven || cost <= bound + 1e-9;
    }
    r.status = proven ? SolveStatus::Optimal : SolveStatus::TimeLimit;
    r.extra["cbc_nodes"] = nodes;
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
