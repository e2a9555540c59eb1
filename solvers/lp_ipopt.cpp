// LP relaxation solved by Ipopt (interior point, sparse Jacobian, zero Hessian)
// plus randomized rounding (Raghavan & Thompson 1987; for set cover see
// Vazirani, "Approximation Algorithms", ch. 14):
//   rcc = 1:  min c^T x  s.t.  sum_{j ∋ i} x_j >= 1,  0 <= x <= 1
//   rcc < 1:  min c^T x  s.t.  y_i - sum_{j ∋ i} x_j <= 0,  sum_i a_i y_i >= R,  0 <= x, y <= 1
// The lower bound is not Ipopt's objective (interior points are approximate)
// but the value of a dual-feasible point built from Ipopt's multipliers, valid
// by weak duality for any multipliers >= 0:
//   rcc = 1:  LB = sum_i u_i - sum_j max(0, sum_{i in S_j} u_i - c_j)
//   rcc < 1:  LB = q R - sum_i max(0, q a_i - p_i) - sum_j max(0, sum_{i in S_j} p_i - c_j)
// (the max terms are the duals of the upper bounds x <= 1, y <= 1), rounded up
// for integral costs. The LP is solved by row generation (the cutting-plane
// scheme of Dantzig, Fulkerson & Johnson 1954, here for coverage rows): a
// subset of the rows first, then the rows its solution violates. Rounding:
// select view j with probability min(1, alpha x_j), complete greedily, remove
// redundant views; repeated, best kept.
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <optional>
#include <random>
#include <sstream>

#include "solvers/child.hpp"

#include "solvers/coverage.hpp"
#include "solvers/solvers.hpp"

namespace vp {

namespace {
using Ipopt::Index;
using Ipopt::Number;

class CoverLp final : public Ipopt::TNLP {
 public:
  // The LP over the coverage rows of `rows` (coverable faces) only. For
  // rcc < 1 each left-out face counts as covered (y_i = 1 without its row):
  // `left_out` is their weight, taken off the target. Either way the LP is
  // a relaxation of the full one, and its dual bound a bound for the full LP.
  CoverLp(const Problem& p, const Termination& term, std::vector<Index> rows, double left_out)
      : p_(p), term_(term), rows_(std::move(rows)), left_out_(left_out) {
    const Instance& inst = p.inst;
    partial_ = p.rcc < 1.0;
    n_ = static_cast<Index>(inst.num_views());
    nvars_ = n_ + (partial_ ? static_cast<Index>(rows_.size()) : 0);
    ncons_ = static_cast<Index>(rows_.size()) + (partial_ ? 1 : 0);
    for (std::size_t k = 0; k < rows_.size(); ++k) {
      for (ViewId v : inst.views_of(FaceId(rows_[k]))) {
        jr_.push_back(static_cast<Index>(k));
        jc_.push_back(v.value());
        jv_.push_back(partial_ ? -1.0 : 1.0);
      }
      if (partial_) {
        jr_.push_back(static_cast<Index>(k));
        jc_.push_back(n_ + static_cast<Index>(k));
        jv_.push_back(1.0);
      }
    }
    if (partial_)
      for (std::size_t k = 0; k < rows_.size(); ++k) {
        jr_.push_back(static_cast<Index>(rows_.size()));
        jc_.push_back(n_ + static_cast<Index>(k));
        jv_.push_back(inst.face_weight[rows_[k]]);
      }
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = nvars_;
    m = ncons_;
    nnz_jac = static_cast<Index>(jv_.size());
    nnz_h = 0;  // linear program: the Hessian of the Lagrangian is zero
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index j = 0; j < n; ++j) xl[j] = 0, xu[j] = 1;
    for (Index i = 0; i < m; ++i) {
      if (!partial_)
        gl[i] = 1, gu[i] = 2e19;
      else if (i < static_cast<Index>(rows_.size()))
        gl[i] = -2e19, gu[i] = 0;
      else
        gl[i] = p_.required - left_out_, gu[i] = 2e19;
    }
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    for (Index j = 0; j < n; ++j) x[j] = 0.5;
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = 0;
    for (Index j = 0; j < n_; ++j) f += p_.inst.view_cost[j] * x[j];
    return true;
  }
  bool eval_grad_f(Index n, const Number*, bool, Number* g) override {
    for (Index j = 0; j < n; ++j) g[j] = j < n_ ? p_.inst.view_cost[j] : 0.0;
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    for (Index i = 0; i < m; ++i) g[i] = 0;
    for (std::size_t k = 0; k < jv_.size(); ++k) g[jr_[k]] += jv_[k] * x[jc_[k]];
    return true;
  }
  bool eval_jac_g(Index, const Number*, bool, Index, Index nele, Index* ir, Index* jc, Number* v) override {
    if (!v) {
      for (Index k = 0; k < nele; ++k) ir[k] = jr_[k], jc[k] = jc_[k];
    } else {
      for (Index k = 0; k < nele; ++k) v[k] = jv_[k];
    }
    return true;
  }
  bool eval_h(Index, const Number*, bool, Number, Index, const Number*, bool, Index, Index*, Index*, Number*) override {
    return true;
  }
  // Stops Ipopt when the next iteration would likely overrun the time limit
  // (an iteration on a large LP can take a good part of a second), keeping
  // `reserve_` seconds for the rounding.
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number, Number, Number,
                             Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    double now = term_.elapsed();
    if (last_ >= 0) slowest_ = std::max(slowest_, now - last_);
    last_ = now;
    return !term_.stop() && term_.remaining() > 1.5 * slowest_ + reserve_;
  }
  void set_reserve(double seconds) { reserve_ = seconds; }
  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* x, const Number*, const Number*, Index m,
                         const Number*, const Number* lambda, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    x_.assign(x, x + n_);
    lambda_.assign(lambda, lambda + m);
    obj_ = obj;
  }

  // Ipopt's multipliers of the coverage rows, by face (0 for the rows left
  // out): the bound certificate (solution.hpp).
  std::vector<double> multipliers() const {
    std::vector<double> u(p_.inst.num_faces(), 0.0);
    if (!lambda_.empty())
      for (std::size_t k = 0; k < rows_.size(); ++k) u[rows_[k]] = std::abs(lambda_[k]);
    return u;
  }

  // The weak-duality bound of the header comment from the multipliers.
  double dual_bound() const {
    const Instance& inst = p_.inst;
    if (lambda_.empty()) return 0;
    const std::vector<double> u = multipliers();
    double lb = 0;
    if (!partial_) {
      for (std::size_t k = 0; k < rows_.size(); ++k) lb += u[rows_[k]];
    } else {
      double q = std::abs(lambda_.back());
      lb = q * (p_.required - left_out_);
      for (std::size_t k = 0; k < rows_.size(); ++k) lb -= std::max(0.0, q * inst.face_weight[rows_[k]] - u[rows_[k]]);
    }
    for (std::size_t j = 0; j < inst.num_views(); ++j) {
      double s = 0;
      for (FaceId f : inst.faces_of(ViewId(static_cast<std::int32_t>(j)))) s += u[f.index()];
      lb -= std::max(0.0, s - inst.view_cost[j]);
    }
    return std::max(0.0, lb);
  }

  const std::vector<double>& x() const { return x_; }
  double objective() const { return obj_; }
  Ipopt::SolverReturn status() const { return status_; }

 private:
  const Problem& p_;
  const Termination& term_;
  std::vector<Index> rows_;
  double left_out_ = 0;
  bool partial_ = false;
  Index n_ = 0, nvars_ = 0, ncons_ = 0;
  std::vector<Index> jr_, jc_;
  std::vector<Number> jv_;
  std::vector<double> x_, lambda_;
  double obj_ = 0, last_ = -1, slowest_ = 0, reserve_ = 0;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
};

// What the Ipopt child hands over after each round of row generation, so
// that a child ended at the deadline still gives its last round. On the
// pipe: the frame's length in doubles, then complete, status, objective,
// bound, the round count, 4 doubles per round, x (one per view) and the
// multipliers of the best bound (one per face, or none).
struct LpRound {
  double rows = 0, seconds = 0, ipopt_status = 0, objective = 0;
};
struct LpFrame {
  bool complete = false;  // no row of the whole LP is violated: objective is the LP's
  int ipopt_status = -100;
  double objective = 0;
  double bound = 0;  // the best dual bound of all rounds
  std::vector<LpRound> rounds;
  std::vector<double> x, u;

  std::string encode() const {
    std::vector<double> out = {0,     static_cast<double>(complete),     static_cast<double>(ipopt_status), objective,
                               bound, static_cast<double>(rounds.size())};
    for (const auto& r : rounds) out.insert(out.end(), {r.rows, r.seconds, r.ipopt_status, r.objective});
    out.insert(out.end(), x.begin(), x.end());
    out.insert(out.end(), u.begin(), u.end());
    out[0] = static_cast<double>(out.size());
    return std::string(reinterpret_cast<const char*>(out.data()), out.size() * sizeof(double));
  }

  // The last complete frame of the child's output; nothing when no round
  // finished (or the child failed, or was ended while it sent its first).
  static std::optional<LpFrame> last_of(const std::string& bytes, std::size_t num_views) {
    constexpr std::size_t kHead = 6;
    std::optional<LpFrame> last;
    std::vector<double> in(bytes.size() / sizeof(double));
    if (in.empty()) return last;  // no round finished (memcpy from an empty vector's null data is undefined)
    std::memcpy(in.data(), bytes.data(), in.size() * sizeof(double));
    for (std::size_t at = 0; at + kHead <= in.size() && in[at] >= kHead;) {
      const auto len = static_cast<std::size_t>(in[at]);
      if (at + len > in.size()) break;  // the child was ended while it sent this frame
      const double* f = in.data() + at;
      LpFrame fr;
      fr.complete = f[1] != 0;
      fr.ipopt_status = static_cast<int>(f[2]);
      fr.objective = f[3];
      fr.bound = f[4];
      const auto nr = static_cast<std::size_t>(f[5]);
      for (std::size_t k = 0; k < nr; ++k) {
        const double* q = f + kHead + 4 * k;
        fr.rounds.push_back({q[0], q[1], q[2], q[3]});
      }
      const double* x_at = f + kHead + 4 * nr;
      fr.x.assign(x_at, x_at + num_views);
      fr.u.assign(x_at + num_views, f + len);
      last = std::move(fr);
      at += len;
    }
    return last;
  }
};

void configure_ipopt(Ipopt::IpoptApplication& app, const ParamSet& params) {
  app.Options()->SetStringValue("sb", "yes");
  app.Options()->SetNumericValue("tol", params.get_real("tol"));
  app.Options()->SetIntegerValue("print_level", static_cast<int>(params.get_int("log")));
  app.Options()->SetStringValue("mehrotra_algorithm", "yes");  // Ipopt's advice for LPs
  app.Options()->SetStringValue("jac_c_constant", "yes");
  app.Options()->SetStringValue("jac_d_constant", "yes");
  app.Options()->SetStringValue("hessian_constant", "yes");
  // MUMPS: approximate minimum degree ordering, and a fifth more working
  // memory than it estimates instead of ten times (Ipopt's default), which
  // it zeroed at every factorisation; on the first rows below MUMPS's
  // automatic choice of ordering was several times slower
  // (docs/performance.md, lp-ipopt). Ipopt grows the memory itself when
  // MUMPS asks for more.
  app.Options()->SetIntegerValue("mumps_pivot_order", 0);
  app.Options()->SetIntegerValue("mumps_mem_percent", 20);
  // No ipopt.opt from the working directory: a run depends only on its
  // parameters, which the solution file records.
  std::istringstream no_options_file;
  if (app.Initialize(no_options_file) != Ipopt::Solve_Succeeded)
    throw std::runtime_error("Ipopt initialisation failed");
}

// Row generation (lazy constraints): solve the LP over a subset of the
// coverage rows, then add the rows its solution violates, until it violates
// none; that solution is then optimal for the whole LP. Each round is a
// relaxation of the whole LP, so its dual bound holds whenever time runs
// out. Ipopt's cost grows with the rows and their views (each row hands
// MUMPS a dense block over its views), while few rows bind: those of the
// faces that few views see. So the first rows are the faces with the fewest
// views; a round at most doubles the rows; and once few rows are violated,
// the rows only just covered come too, which ends the knot's long tail of
// rounds that each added a handful of rows.
class RowGeneration {
 public:
  RowGeneration(const Problem& p, const ParamSet& params) : p_(p), in_(p.inst.num_faces(), 0) {
    const Instance& inst = p.inst;
    for (std::size_t i = 0; i < inst.num_faces(); ++i)
      if (inst.coverable(FaceId(static_cast<std::int32_t>(i)))) candidates_.push_back(static_cast<Index>(i));
    auto degree = [&](Index f) { return inst.views_of(FaceId(f)).size(); };
    std::stable_sort(candidates_.begin(), candidates_.end(), [&](Index a, Index b) { return degree(a) < degree(b); });
    const auto first_rows = static_cast<std::size_t>(params.get_int("rows"));
    const std::size_t first = first_rows > 0 ? std::min(first_rows, candidates_.size()) : candidates_.size();
    rows_.assign(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(first));
    for (Index f : rows_) in_[f] = 1;
    for (Index f : candidates_)
      if (!in_[f]) left_out_ += inst.face_weight[f];
    // "Few" violated rows and "only just covered": below an eighth of the
    // rows and coverage below 1.05 at full cover; at partial cover, where
    // the LP leaves many faces fractionally covered and so needs more rows
    // (12 000 of the knot's 20 917), below half and 1.1; those settings at
    // full cover were slower there (docs/performance.md, lp-ipopt).
    near_coverage_ = p.rcc < 1.0 ? 1.1 : 1.05;
    few_ = p.rcc < 1.0 ? 2 : 8;
  }

  const std::vector<Index>& rows() const { return rows_; }
  double left_out() const { return left_out_; }

  // Adds the rows x violates (and, when they are few, the nearly violated
  // ones), at most doubling the rows; false when x violates none.
  bool extend(const std::vector<double>& x) {
    const Instance& inst = p_.inst;
    std::vector<std::pair<double, Index>> violated, near;  // (coverage of the row, face)
    for (Index f : candidates_) {
      if (in_[f]) continue;
      double c = 0;
      for (ViewId v : inst.views_of(FaceId(f))) c += x[v.index()];
      if (c < 1 - 1e-6)
        violated.emplace_back(c, f);
      else if (c < near_coverage_)
        near.emplace_back(c, f);
    }
    if (violated.empty()) return false;
    if (violated.size() < rows_.size() / few_) violated.insert(violated.end(), near.begin(), near.end());
    std::sort(violated.begin(), violated.end());
    violated.resize(std::min(violated.size(), rows_.size()));
    for (const auto& [c, f] : violated) {
      rows_.push_back(f);
      in_[f] = 1;
      left_out_ -= inst.face_weight[f];
    }
    return true;
  }

 private:
  const Problem& p_;
  std::vector<Index> candidates_, rows_;
  std::vector<char> in_;
  double left_out_ = 0;  // weight of the coverable faces without a row
  double near_coverage_ = 1.05;
  std::size_t few_ = 8;
};

// The child's work: rounds of row generation until the LP is complete or
// Ipopt fails, one frame sent per round.
void solve_lp_by_rows(const Problem& p, const ParamSet& params, const Termination& term, double deadline,
                      double reserve, const std::function<void(const std::string&)>& send) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  configure_ipopt(*app, params);
  RowGeneration gen(p, params);
  LpFrame frame;
  for (;;) {
    const double t0 = term.elapsed();
    Ipopt::SmartPtr<CoverLp> lp = new CoverLp(p, term, gen.rows(), gen.left_out());
    lp->set_reserve(reserve);
    app->Options()->SetNumericValue("max_cpu_time", std::max(0.01, deadline - term.elapsed()));
    const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(lp);
    const bool solved = st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level;
    if (const double b = lp->dual_bound(); b > frame.bound || frame.u.empty()) {
      frame.bound = std::max(frame.bound, b);
      frame.u = lp->multipliers();
    }
    if (!lp->x().empty()) frame.x = lp->x();
    frame.x.resize(p.inst.num_views(), 0.0);
    frame.rounds.push_back(
        {static_cast<double>(gen.rows().size()), term.elapsed() - t0, static_cast<double>(st), lp->objective()});
    frame.ipopt_status = static_cast<int>(st);
    frame.objective = lp->objective();
    frame.complete = solved && !gen.extend(frame.x);
    send(frame.encode());
    if (!solved || frame.complete) return;
  }
}

struct Rounded {
  std::vector<ViewId> selected;
  double cost = std::numeric_limits<double>::infinity();
};

// Randomized rounding of the LP point (round 0: the views with x_j >= 1/2),
// each completed greedily and pruned; the best cover, or none when the
// target cannot be met.
std::optional<Rounded> round_lp_point(const Problem& p, const ParamSet& params, const Termination& term,
                                      const std::vector<double>& x, double bound, Progress& progress) {
  const Instance& inst = p.inst;
  const double alpha = params.get_real("alpha");
  const std::int64_t rounds = params.get_int("rounds");
  std::mt19937_64 rng(p.seed);
  auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  Rounded best;
  CoverState s(inst);
  // Round 0 always runs, so a stopped solve still returns an answer.
  for (std::int64_t round = 0; round < rounds && (round == 0 || !term.stop()); ++round) {
    s.clear();
    for (std::size_t j = 0; j < x.size(); ++j) {
      // Round 0 is deterministic: the views the LP takes (x_j >= 1/2).
      const bool take = round == 0 ? x[j] >= 0.5 : uniform() < std::min(1.0, alpha * x[j]);
      if (take) s.select(ViewId(static_cast<std::int32_t>(j)));
    }
    greedy_order(inst, p.required, s);
    if (s.covered() < p.required) return std::nullopt;
    remove_redundant(s, p.required);
    if (s.cost() < best.cost) {
      best.cost = s.cost();
      best.selected = s.order();
      progress.improved(best.cost, fmt::format("rounding {}", round));
    }
    if (best.cost <= bound + 1e-9 || term.target_reached(best.cost)) break;
  }
  return best;
}

class LpIpopt final : public Solver {
 public:
  SolverResult solve(const Problem& p, const ParamSet& params, const Termination& term, Progress& progress) override {
    const Instance& inst = p.inst;
    SolverResult r;
    // One greedy run first: the fallback answer, and the measure of what a
    // rounding round costs (reserved from Ipopt's time).
    const double t_start = term.elapsed();
    {
      CoverState g(inst);
      greedy_order(inst, p.required, g);
      if (g.covered() < p.required) return infeasible(std::move(r));
    }
    const double round_cost = term.elapsed() - t_start;
    // Ipopt runs in a child process (solvers/child.hpp): its first
    // factorisation on a large LP cannot be interrupted from a callback.
    const double deadline = term.time_limit() - 2 * round_cost - 0.02;
    const double lp_start = term.elapsed();
    const ChildResult child = run_in_child(
        term, deadline,
        [&](const std::function<void(const std::string&)>& send) {
          solve_lp_by_rows(p, params, term, deadline, 2 * round_cost + 0.02, send);
        },
        &progress, "LP (Ipopt): row generation");
    if (!child.retried_after.empty())
      r.warnings.push_back("Ipopt's process ended early (" + child.retried_after + ") and was run once more");
    if (!child.finished && !child.ended_by_parent)
      r.warnings.push_back("Ipopt's process ended early (" + child.how + ")");
    const LpFrame frame = LpFrame::last_of(child.output, inst.num_views()).value_or(LpFrame{});
    const double lp_objective = frame.complete ? frame.objective : std::nan("");
    nlohmann::json lp_rounds = nlohmann::json::array(), round_s = nlohmann::json::array();
    for (const auto& k : frame.rounds) {
      lp_rounds.push_back({{"rows", static_cast<std::int64_t>(k.rows)},
                           {"ipopt_status", static_cast<int>(k.ipopt_status)},
                           {"objective", k.objective}});
      round_s.push_back(k.seconds);
    }
    r.multipliers = frame.u;
    r.extra["timing"] = {{"lp_s", term.elapsed() - lp_start}, {"lp_rounds_s", round_s}};
    // The optimum is positive (positive costs, rcc > 0): a bound <= 0 means
    // Ipopt gave none in time, reported as no bound rather than a vacuous 0.
    double bound = frame.bound;
    const bool have_bound = bound > 0;
    if (have_bound && integral_costs(inst)) bound = std::ceil(bound - 1e-6);
    if (have_bound)
      progress.bound(bound,
                     std::isfinite(lp_objective)
                         ? fmt::format("LP (Ipopt status {}, objective {:.6g})", frame.ipopt_status, lp_objective)
                         : fmt::format("LP over {} rounds of rows, not complete", lp_rounds.size()));
    r.extra["lp_objective"] = std::isfinite(lp_objective) ? nlohmann::json(lp_objective) : nlohmann::json(nullptr);
    r.extra["ipopt_status"] = frame.ipopt_status;
    r.extra["lp_rounds"] = lp_rounds;
    std::vector<double> x = frame.x;
    x.resize(inst.num_views(), 0.0);  // no LP point (stopped early): rounding is plain greedy
    const auto best = round_lp_point(p, params, term, x, bound, progress);
    if (!best) return infeasible(std::move(r));
    if (best->selected.empty()) {
      r.status = SolveStatus::Error;
      return r;
    }
    r.selected = best->selected;
    const double best_cost = best->cost;
    if (have_bound) r.lower_bound = std::min(bound, best_cost);
    if (r.multipliers.size() != inst.num_faces()) r.multipliers.clear();
    r.status = have_bound && best_cost <= bound + 1e-9 ? SolveStatus::Optimal
               : term.timed_out()                      ? SolveStatus::TimeLimit
                                                       : SolveStatus::Feasible;
    return r;
  }
};
}  // namespace

SolverEntry lp_ipopt_entry() {
  SolverInfo info{
      "lp-ipopt",
      "LP relaxation by Ipopt (partial-cover form for rcc < 1) with row generation, a weak-duality lower "
      "bound from its multipliers, randomized rounding with greedy completion and redundancy removal",
      "Raghavan & Thompson 1987 (randomized rounding); Waechter & Biegler 2006 (Ipopt); Dantzig, Fulkerson & "
      "Johnson 1954 (row generation)",
      {{"rounds", ParamType::Int, "200", 1, 1e9, "rounding repetitions"},
       {"alpha", ParamType::Real, "1", 0.01, 100, "scale of the selection probabilities alpha * x_j"},
       {"tol", ParamType::Real, "1e-8", 1e-12, 1e-2, "Ipopt convergence tolerance"},
       {"rows", ParamType::Int, "1000", 0, 1e9,
        "coverage rows of the first LP (fewest views first; rows it violates are added); 0 = all"},
       {"log", ParamType::Int, "0", 0, 12, "Ipopt print level (0 = silent)"}},
      {.lower_bound = true, .stochastic = true, .reduces = true}};
  return {info, [] { return std::make_unique<LpIpopt>(); }};
}

}  // namespace vp
