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

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <sstream>
#include <string>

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
  ReportHandler(int fd, int n) : fd_(fd), n_(n) {}
  CbcAction event(CbcEvent e) override {
    if (e == solution || e == heuristicSolution) send_incumbent();
    if (e == node) {
      double b = model_->getBestPossibleObjValue();
      if (b > last_bound_ + 1e-9) {
        last_bound_ = b;
        send(fmt::format("B {}\n", b));
      }
    }
    return noAction;
  }
  CbcEventHandler* clone() const override { return new ReportHandler(*this); }
  void send_incumbent() {
    const double* x = model_->bestSolution();
    if (!x) return;
    std::string line = fmt::format("S {}", model_->getObjValue());
    for (int j = 0; j < n_; ++j)
      if (x[j] > 0.5) line += fmt::format(" {}", j);
    send(line + "\n");
  }
  void send(const std::string& line) {
    const char* p = line.data();
    std::size_t left = line.size();
    while (left > 0) {
      ssize_t w = ::write(fd_, p, left);
      if (w <= 0) return;
      p += w;
      left -= static_cast<std::size_t>(w);
    }
  }

 private:
  int fd_, n_;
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

    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
    const double budget = std::max(0.01, term.remaining());
    pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      ::close(fds[0]);
      CbcModel model(solver);
      CbcMain0(model);
      model.setLogLevel(0);
      model.messageHandler()->setLogLevel(0);
      model.solver()->messageHandler()->setLogLevel(0);
      if (auto* clp = dynamic_cast<OsiClpSolverInterface*>(model.solver())) clp->getModelPtr()->setLogLevel(0);
      model.setBestSolution(start.data(), ncols, s.cost(), true);
      ReportHandler handler(fds[1], n);
      model.passInEventHandler(&handler);
      std::string log = fmt::format("{}", params.get_int("log"));
      std::string seconds = fmt::format("{}", budget);
      std::string seed = fmt::format("{}", static_cast<int>(p.seed % 1000000));
      std::string threads = fmt::format("{}", params.get_int("threads"));
      const char* argv[] = {"vpbench-cbc", "-log", log.c_str(), "-slog", log.c_str(), "-seconds", seconds.c_str(),
                            "-randomCbcSeed", seed.c_str(), "-threads", threads.c_str(), "-solve", "-quit"};
      CbcMain1(static_cast<int>(std::size(argv)), argv, model);
      ReportHandler final_report(fds[1], n);
      if (model.bestSolution()) {
        std::string line = fmt::format("S {}", model.getObjValue());
        for (int j = 0; j < n; ++j)
          if (model.bestSolution()[j] > 0.5) line += fmt::format(" {}", j);
        final_report.send(line + "\n");
      }
      final_report.send(fmt::format("B {}\nF {} {}\n", model.getBestPossibleObjValue(),
                                    model.isProvenOptimal() ? 1 : 0, model.getNodeCount()));
      ::close(fds[1]);
      ::_exit(0);
    }
    ::close(fds[1]);
    std::vector<ViewId> chosen;
    double bound = -1e300;
    bool proven = false, finished = false;
    long long nodes = 0;
    std::string buffer;
    auto parse = [&](const std::string& line) {
      std::istringstream in(line);
      char tag;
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
        int pr;
        in >> pr >> nodes;
        proven = pr == 1;
        finished = true;
      }
    };
    // The child gets its budget plus a small grace for its final report.
    while (!finished) {
      double left = term.time_limit() + 0.2 - term.elapsed();
      if (left <= 0 || (term.stop() && !term.timed_out())) break;  // deadline, or Ctrl-C
      pollfd pfd{fds[0], POLLIN, 0};
      int rc = ::poll(&pfd, 1, static_cast<int>(std::min(left, 0.1) * 1000) + 1);
      if (rc < 0) break;
      if (rc == 0) continue;
      char buf[65536];
      ssize_t got = ::read(fds[0], buf, sizeof buf);
      if (got <= 0) break;  // the child ended (or crashed)
      buffer.append(buf, static_cast<std::size_t>(got));
      for (std::size_t nl; (nl = buffer.find('\n')) != std::string::npos;) {
        parse(buffer.substr(0, nl));
        buffer.erase(0, nl + 1);
      }
    }
    ::close(fds[0]);
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    if (bound < 0) bound = 0;
    if (integral_costs(inst))
      bound = std::ceil(bound - 1e-6);  // integral objective
    if (bound <= 0) bound = 0.0;          // no bound reported before the deadline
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
    bound = std::min(bound, cost);
    progress.improved(cost, "cbc");
    progress.bound(bound, "cbc bound");
    r.selected = chosen;
    r.lower_bound = bound;
    proven = proven || cost <= bound + 1e-9;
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
