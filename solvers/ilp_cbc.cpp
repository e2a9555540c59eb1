// The exact ILP (solvers/cover_model.hpp) with COIN-OR CBC (branch and cut,
// with CBC's default cuts and heuristics as run by its standalone solver),
// warm-started from greedy. Status optimal only with CBC's proof; otherwise
// the best solution and CBC's bound, with the root LP's duals as the bound's
// certificate.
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
#include "solvers/cover_model.hpp"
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

// The LP's row duals as Lagrangian multipliers of the coverage rows (a line
// "U u_0 u_1 ..."): >= 0 for the >= rows of full cover, the negated (<= 0)
// duals of the linking rows y_i - sum x_j <= 0 of partial cover.
std::string multiplier_line(const double* price, int rows, bool partial) {
  std::string line = "U";
  for (int k = 0; k < rows; ++k) line += fmt::format(" {}", std::max(0.0, partial ? -price[k] : price[k]));
  return line + "\n";
}

// What the CBC child reported: incumbents (S cost views...), bounds (B b),
// the LP's row duals (U u...), the end (F proven nodes); a line cut off by
// the deadline is ignored.
struct CbcReport {
  std::vector<ViewId> chosen;
  std::vector<double> row_u;
  double bound = -1e300;
  bool proven = false;
  long long nodes = 0;
};

CbcReport parse_cbc_report(const std::string& output) {
  CbcReport rep;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    if (lines.eof()) break;  // no newline: incomplete
    std::istringstream in(line);
    char tag = 0;
    in >> tag;
    if (tag == 'S') {
      double obj;
      in >> obj;
      std::vector<ViewId> cand;
      for (int j; in >> j;) cand.push_back(ViewId(j));
      rep.chosen = std::move(cand);
    } else if (tag == 'B') {
      double b;
      if (in >> b) rep.bound = std::max(rep.bound, b);
    } else if (tag == 'U') {
      rep.row_u.clear();
      for (double u; in >> u;) rep.row_u.push_back(u);
    } else if (tag == 'F') {
      int pr = 0;
      in >> pr >> rep.nodes;
      rep.proven = pr == 1;
    }
  }
  return rep;
}

// CBC on the cover model in a child process, warm-started from s; its
// report comes back as text (parse_cbc_report).
ChildResult run_cbc(const Problem& p, const CoverModel& model_data, const CoverState& s, int threads, int log,
                    const Termination& term, Progress& progress) {
  const int n = model_data.views;
  const std::vector<int>& faces = model_data.faces;
  const int ny = model_data.partial ? static_cast<int>(faces.size()) : 0;
  const int ncols = model_data.columns();
  OsiClpSolverInterface solver;
  solver.messageHandler()->setLogLevel(0);
  solver.loadProblem(model_data.matrix, model_data.col_lo.data(), model_data.col_hi.data(), model_data.obj.data(),
                     model_data.row_lo.data(), model_data.row_hi.data());
  for (int j = 0; j < n; ++j) solver.setInteger(j);
  std::vector<double> start(ncols, 0.0);
  for (ViewId v : s.order()) start[v.index()] = 1.0;
  for (int k = 0; k < ny; ++k) start[n + k] = s.count(FaceId(faces[k])) > 0 ? 1.0 : 0.0;
  const double budget = std::max(0.01, term.remaining());
  // The child gets its budget plus a small grace for its final report.
  return run_in_child(
      term, term.time_limit() + 0.2,
      [&](const ReportHandler::Send& send) {
        CbcModel model(solver);
        CbcMain0(model);
        model.setLogLevel(0);
        model.messageHandler()->setLogLevel(0);
        model.solver()->messageHandler()->setLogLevel(0);
        if (auto* clp = dynamic_cast<OsiClpSolverInterface*>(model.solver())) clp->getModelPtr()->setLogLevel(0);
        model.setBestSolution(start.data(), ncols, s.cost(), true);
        ReportHandler handler(send, n);
        model.passInEventHandler(&handler);
        const std::string log_level = fmt::format("{}", log);
        const std::string seconds = fmt::format("{}", budget);
        const std::string seed = fmt::format("{}", static_cast<int>(p.seed % 1000000));
        const std::string thread_count = fmt::format("{}", threads);
        const char* argv[] = {
            "vpbench-cbc",   "-log",           log_level.c_str(), "-slog",    log_level.c_str(),    "-seconds",
            seconds.c_str(), "-randomCbcSeed", seed.c_str(),      "-threads", thread_count.c_str(), "-solve",
            "-quit"};
        // The LP relaxation first: its value is a valid bound even when the
        // deadline comes before CBC's root cuts report one (large
        // partial-cover models); CBC then starts from this basis.
        model.solver()->initialSolve();
        if (model.solver()->isProvenOptimal()) {
          send(fmt::format("B {}\n", model.solver()->getObjValue()));
          send(multiplier_line(model.solver()->getRowPrice(), static_cast<int>(faces.size()), model_data.partial));
        }
        CbcMain1(static_cast<int>(std::size(argv)), argv, model);
        handler.send_incumbent(model);
        send(fmt::format("B {}\nF {} {}\n", model.getBestPossibleObjValue(), model.isProvenOptimal() ? 1 : 0,
                         model.getNodeCount()));
      },
      &progress, "CBC: branch and cut");
}

}  // namespace

SolverResult branch_and_cut(const Problem& p, const CoverState& s, int threads, int log, const Termination& term,
                            Progress& progress) {
  const Instance& inst = p.inst;
  const CoverModel model_data = build_cover_model(inst, p.rcc);
  const std::vector<int>& faces = model_data.faces;
  const ChildResult child = run_cbc(p, model_data, s, threads, log, term, progress);
  SolverResult r;
  if (!child.retried_after.empty())
    r.warnings.push_back("CBC's process ended early (" + child.retried_after + ") and was run once more");
  if (!child.finished && !child.ended_by_parent) r.warnings.push_back("CBC's process ended early (" + child.how + ")");
  CbcReport rep = parse_cbc_report(child.output);
  // With positive costs and rcc > 0 the optimum is positive: a bound <= 0
  // means CBC reported none before the deadline (its root LP unfinished on
  // large partial-cover models). Then there is no bound, rather than a
  // vacuous 0.
  double bound = rep.bound;
  bool have_bound = bound > 0;
  if (have_bound && integral_costs(inst)) bound = std::ceil(bound - 1e-6);  // integral objective
  // Keep the better of CBC's incumbent and the warm start (CBC may return
  // none when stopped before it accepted one).
  CoverState check(inst);
  for (ViewId v : rep.chosen) check.select(v);
  const std::vector<ViewId> chosen = rep.chosen.empty() || check.covered() < p.required || check.cost() > s.cost()
                                         ? s.order()
                                         : greedy_ordering(inst, rep.chosen);  // selection order for tours and plots
  double cost = 0;
  for (ViewId v : chosen) cost += inst.view_cost[v.index()];
  progress.improved(cost, "cbc");
  r.selected = chosen;
  // CBC's proof with integral costs may rest on the cutoff (no cover
  // below the incumbent minus one) while its best possible value stays at
  // the root's: a proven optimum is its own bound.
  bool proven = rep.proven;
  if (proven) {
    bound = cost;
    have_bound = true;
  }
  if (have_bound) {
    bound = std::min(bound, cost);
    progress.bound(bound, "cbc bound");
    r.lower_bound = bound;
    proven = proven || cost <= bound + 1e-9;
  }
  if (rep.row_u.size() == faces.size()) {
    r.multipliers.assign(inst.num_faces(), 0.0);
    for (std::size_t k = 0; k < faces.size(); ++k) r.multipliers[faces[k]] = rep.row_u[k];
  }
  if (have_bound) r.bound_proof = proof_beyond(inst, p.rcc, r.multipliers, bound, "branch-and-cut (CBC)");
  r.status = proven ? SolveStatus::Optimal : SolveStatus::TimeLimit;
  r.extra["cbc_nodes"] = rep.nodes;
  return r;
}

namespace {
class IlpCbc final : public Solver {
 public:
  SolverResult solve(const Problem& p, const ParamSet& params, const Termination& term, Progress& progress) override {
    CoverState s(p.inst);
    greedy_order(p.inst, p.required, s);
    if (s.covered() < p.required) return infeasible();
    remove_redundant(s, p.required);
    progress.improved(s.cost(), "greedy warm start");
    return branch_and_cut(p, s, static_cast<int>(params.get_int("threads")), static_cast<int>(params.get_int("log")),
                          term, progress);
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
                  {.proves_optimality = true, .lower_bound = true, .anytime = true, .reduces = true}};
  return {info, [] { return std::make_unique<IlpCbc>(); }};
}

}  // namespace vp
