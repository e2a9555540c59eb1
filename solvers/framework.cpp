// Parameters, termination, progress and the complete run (reductions, solve,
// map back, verification) shared by every solver.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <tuple>

#include "core/error.hpp"
#include "core/memory.hpp"
#include "core/names.hpp"
#include "solution/verify.hpp"
#include "solvers/components.hpp"
#include "solvers/coverage.hpp"
#include "solvers/reduce.hpp"
#include "solvers/solvers.hpp"
#include "solvers/solver.hpp"

namespace vp {

namespace {
constexpr NameTable<ParamType, 5> kParamTypeNames{{{ParamType::Int, "int"},
                                                   {ParamType::Real, "real"},
                                                   {ParamType::Bool, "bool"},
                                                   {ParamType::String, "string"},
                                                   {ParamType::RealList, "real-list"}}};
}  // namespace

std::string to_string(ParamType t) { return name_of(kParamTypeNames, t); }

namespace {
bool parse_double(const std::string& s, double& v) {
  const char* b = s.data();
  if (!s.empty() && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(v);
}
std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}
void check_value(const ParamSpec& p, const std::string& v) {
  auto bad = [&](const std::string& why) {
    throw InputError("", "", fmt::format("--param {}={}: {}", p.name, v, why));
  };
  double d;
  switch (p.type) {
    case ParamType::Int: {
      long long i;
      auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), i);
      if (ec != std::errc() || ptr != v.data() + v.size()) bad("expected an integer");
      if (i < p.min || i > p.max) bad(fmt::format("out of range [{}, {}]", p.min, p.max));
      break;
    }
    case ParamType::Real:
      if (!parse_double(v, d)) bad("expected a finite number");
      if (d < p.min || d > p.max) bad(fmt::format("out of range [{}, {}]", p.min, p.max));
      break;
    case ParamType::Bool:
      if (v != "true" && v != "false" && v != "1" && v != "0") bad("expected true or false");
      break;
    case ParamType::RealList: {
      auto items = split_list(v);
      if (items.empty()) bad("expected a comma-separated list of numbers");
      for (const auto& it : items) {
        if (!parse_double(it, d)) bad(fmt::format("'{}' is not a number", it));
        if (d < p.min || d > p.max) bad(fmt::format("{} out of range [{}, {}]", it, p.min, p.max));
      }
      break;
    }
    case ParamType::String:
      break;
  }
}
}  // namespace

ParamSet ParamSet::parse(const SolverInfo& info, const std::vector<std::string>& kv) {
  ParamSet ps;
  ps.specs_ = info.params;
  for (const auto& p : info.params) ps.values_[p.name] = p.default_value;
  for (const auto& item : kv) {
    auto eq = item.find('=');
    if (eq == std::string::npos) throw InputError("", "", fmt::format("--param '{}' is not key=value", item));
    std::string k = item.substr(0, eq), v = item.substr(eq + 1);
    auto it = std::find_if(info.params.begin(), info.params.end(), [&](const ParamSpec& p) { return p.name == k; });
    if (it == info.params.end()) {
      std::string names;
      for (const auto& p : info.params) names += (names.empty() ? "" : ", ") + p.name;
      throw InputError(
          "", "",
          fmt::format("solver {} has no parameter '{}' (it has: {})", info.name, k, names.empty() ? "none" : names));
    }
    check_value(*it, v);
    ps.values_[k] = v;
  }
  return ps;
}

const ParamSpec& ParamSet::spec(const std::string& name, ParamType t) const {
  for (const auto& p : specs_)
    if (p.name == name && p.type == t) return p;
  throw std::logic_error("no parameter " + name + " of type " + to_string(t));
}

std::int64_t ParamSet::get_int(const std::string& name) const {
  spec(name, ParamType::Int);
  return std::stoll(values_.at(name));
}
double ParamSet::get_real(const std::string& name) const {
  spec(name, ParamType::Real);
  double d = 0;
  parse_double(values_.at(name), d);
  return d;
}
bool ParamSet::get_bool(const std::string& name) const {
  spec(name, ParamType::Bool);
  const auto& v = values_.at(name);
  return v == "true" || v == "1";
}
const std::string& ParamSet::get_string(const std::string& name) const {
  spec(name, ParamType::String);
  return values_.at(name);
}
std::vector<double> ParamSet::get_list(const std::string& name) const {
  spec(name, ParamType::RealList);
  std::vector<double> out;
  for (const auto& it : split_list(values_.at(name))) {
    double d = 0;
    parse_double(it, d);
    out.push_back(d);
  }
  return out;
}
nlohmann::json ParamSet::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& p : specs_) {
    const auto& v = values_.at(p.name);
    switch (p.type) {
      case ParamType::Int:
        j[p.name] = std::stoll(v);
        break;
      case ParamType::Real:
        j[p.name] = get_real(p.name);
        break;
      case ParamType::Bool:
        j[p.name] = get_bool(p.name);
        break;
      case ParamType::RealList:
        j[p.name] = get_list(p.name);
        break;
      case ParamType::String:
        j[p.name] = v;
        break;
    }
  }
  return j;
}

Termination::Termination(double time_limit_s, std::int64_t iteration_limit, double target,
                         const std::atomic<bool>* external)
    : start_(std::chrono::steady_clock::now()),
      time_limit_(time_limit_s),
      iteration_limit_(iteration_limit),
      target_(target),
      external_(external) {}

double Termination::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}
double Termination::remaining() const { return std::max(0.0, time_limit_ - elapsed()); }
bool Termination::timed_out() const { return elapsed() >= time_limit_; }
bool Termination::stop() const { return timed_out() || (external_ && external_->load(std::memory_order_relaxed)); }

// Progress on stderr is advice: a stderr that cannot be written (a full
// device) must not end the run, so its failures are ignored.
static void say(const std::string& line) { std::fputs(line.c_str(), stderr); }

void Progress::improved(double objective, const std::string& comment) {
  if (!(objective < best_)) return;
  best_ = objective;
  trace_.push_back({term_.elapsed(), best_, bound_});
  print(comment);
}

void Progress::bound(double lb, const std::string& comment) {
  if (bound_ && !(lb > *bound_)) return;
  bound_ = lb;
  trace_.push_back({term_.elapsed(), best_, bound_});
  print(comment);
}

void Progress::heartbeat(const std::string& comment) {
  if (verbose_ && term_.elapsed() - last_print_ >= kHeartbeatSeconds) print(comment);
}

void Progress::note(const std::string& comment) { print(comment); }

void Progress::print(const std::string& comment) {
  if (!verbose_) return;
  last_print_ = term_.elapsed();
  std::string ub = std::isfinite(best_) ? fmt::format("{:.6g}", best_) : "-";
  std::string lb = bound_ ? fmt::format("{:.6g}", *bound_) : "-";
  std::string gap =
      (bound_ && std::isfinite(best_) && best_ > 0) ? fmt::format("{:.2f}%", 100 * (best_ - *bound_) / best_) : "-";
  say(fmt::format("{:>9.3f}s  ub {:>12}  lb {:>12}  gap {:>8}  {}\n", term_.elapsed(), ub, lb, gap, comment));
}

const SolverEntry& find_solver(const std::string& name) {
  for (const auto& e : solver_registry())
    if (e.info.name == name) return e;
  std::string names;
  for (const auto& e : solver_registry()) names += (names.empty() ? "" : ", ") + e.info.name;
  throw InputError("", "", fmt::format("unknown solver '{}' (known: {})", name, names));
}

// A component with one view: every cover holds it, so it is the optimum,
// proven by multipliers cost / faces on each of its faces (L(u) = cost).
static SolverResult only_view(const Instance& sub) {
  SolverResult r;
  r.selected = {ViewId(0)};
  r.status = SolveStatus::Optimal;
  r.lower_bound = sub.view_cost[0];
  r.multipliers.assign(sub.num_faces(), sub.view_cost[0] / static_cast<double>(sub.num_faces()));
  return r;
}

// Full cover splits into the independent components: each is solved as its own
// instance with a share of the remaining time proportional to its nonzeros,
// and the answers are merged (statuses: the weakest; bounds: the sum).
static SolverResult solve_components(const Instance& work, const Components& comps, const Problem& p,
                                     const SolverEntry& entry, const ParamSet& params, const Termination& term,
                                     bool verbose) {
  std::vector<std::vector<std::int32_t>> views(comps.count), faces(comps.count);
  for (std::size_t j = 0; j < work.num_views(); ++j)
    if (comps.of_view[j] >= 0) views[comps.of_view[j]].push_back(static_cast<std::int32_t>(j));
  for (std::size_t i = 0; i < work.num_faces(); ++i)
    if (comps.of_face[i] >= 0) faces[comps.of_face[i]].push_back(static_cast<std::int32_t>(i));
  std::vector<std::size_t> nnz(comps.count, 0);
  std::size_t nnz_left = 0;
  for (int c = 0; c < comps.count; ++c) {
    for (auto j : views[c]) nnz[c] += work.faces_of(ViewId(j)).size();
    nnz_left += nnz[c];
  }
  SolverResult merged;
  merged.status = SolveStatus::Optimal;
  std::vector<double> multipliers(work.num_faces(), 0.0);
  bool all_multipliers = true;
  double bound = 0;
  bool all_bounds = true;
  auto rank = [](SolveStatus s) {  // weakest wins
    constexpr std::array kStrongestFirst{SolveStatus::Optimal,     SolveStatus::Feasible,   SolveStatus::TimeLimit,
                                         SolveStatus::Interrupted, SolveStatus::Infeasible, SolveStatus::Error};
    return std::find(kStrongestFirst.begin(), kStrongestFirst.end(), s) - kStrongestFirst.begin();
  };
  for (int c = 0; c < comps.count; ++c) {
    std::vector<std::int32_t> local(work.num_faces(), -1);
    for (std::size_t k = 0; k < faces[c].size(); ++k) local[faces[c][k]] = static_cast<std::int32_t>(k);
    Instance sub;
    sub.name = fmt::format("{} component {}", work.name, c);
    for (auto i : faces[c]) sub.face_weight.push_back(work.face_weight[i]);
    for (auto j : views[c]) {
      sub.view_cost.push_back(work.view_cost[j]);
      for (FaceId f : work.faces_of(ViewId(j))) sub.set_faces.push_back(FaceId(local[f.index()]));
      sub.set_offsets.push_back(static_cast<std::int64_t>(sub.set_faces.size()));
    }
    sub.finalize("component");
    const double share =
        term.remaining() * static_cast<double>(nnz[c]) / static_cast<double>(std::max<std::size_t>(nnz_left, 1));
    nnz_left -= nnz[c];
    Problem q{sub, p.rcc, required_weight(sub.coverable_weight(), p.rcc), p.seed, false};
    SolverResult r;
    if (sub.num_views() == 1) {
      r = only_view(sub);
    } else if (term.stop()) {
      // Out of time: the remaining components get pruned greedy.
      CoverState g(sub);
      greedy_order(sub, q.required, g);
      remove_redundant(g, q.required);
      r.selected = g.order();
      r.status = g.covered() >= q.required ? SolveStatus::TimeLimit : SolveStatus::Infeasible;
    } else {
      Termination t(std::max(0.05, share), term.iteration_limit(), -1, term.external());
      Progress quiet(t, false);
      r = entry.make()->solve(q, params, t, quiet);
    }
    if (verbose)
      say(fmt::format("component {}/{}: {} views x {} faces -> {} views ({})\n", c + 1, comps.count, sub.num_views(),
                      sub.num_faces(), r.selected.size(), to_string(r.status)));
    if (rank(r.status) > rank(merged.status)) merged.status = r.status;
    for (ViewId v : r.selected) merged.selected.push_back(ViewId(views[c][v.index()]));
    if (r.lower_bound)
      bound += *r.lower_bound;
    else
      all_bounds = false;
    // Faces and views of different components are disjoint, so L(u) of the
    // union is the sum of the components' L(u).
    if (r.multipliers.size() == faces[c].size())
      for (std::size_t k = 0; k < faces[c].size(); ++k) multipliers[faces[c][k]] = r.multipliers[k];
    else
      all_multipliers = false;
    if (!r.bound_proof.empty()) merged.bound_proof = r.bound_proof;
    for (const std::string& w : r.warnings) merged.warnings.push_back(fmt::format("component {}: {}", c + 1, w));
  }
  if (all_bounds) merged.lower_bound = bound;
  if (all_multipliers) merged.multipliers = std::move(multipliers);
  merged.extra["components"] = comps.count;
  return merged;
}

// The certificate of the original instance's faces: the nonzero multipliers
// and the bound they prove (computed by the verifier's own function).
static void attach_certificate(const Instance& inst, double rcc, const std::vector<double>& u, Solution& sol) {
  BoundCertificate cert;
  for (std::size_t i = 0; i < u.size(); ++i)
    if (u[i] > 0) cert.multipliers.emplace_back(FaceId(static_cast<std::int32_t>(i)), u[i]);
  cert.value = lagrangian_bound(inst, rcc, u);
  sol.certificate = std::move(cert);
}

void keep_bound_verifiable(const Instance& inst, const std::vector<double>& u, const Termination& term, Solution& sol) {
  if (!sol.lower_bound || !sol.bound_proof.empty() || u.empty()) return;
  // attach_certificate computed L(u) of these multipliers: not again.
  const double proved =
      sol.certificate ? certified_bound(inst, sol.rcc, u, sol.certificate->value) : certified_bound(inst, sol.rcc, u);
  if (*sol.lower_bound <= proved + 1e-9 * std::max(1.0, std::abs(proved))) return;
  sol.extra["bound_not_certified"] = *sol.lower_bound;
  sol.lower_bound = proved;
  if (sol.status == SolveStatus::Optimal && proved < sol.objective * (1 - 1e-9) - 1e-9)
    sol.status = term.timed_out() ? SolveStatus::TimeLimit : SolveStatus::Feasible;
}

// The cost and the covered fraction of the coverable weight of `views`.
static std::pair<double, double> cost_and_coverage(const Instance& inst, const std::vector<ViewId>& views) {
  std::vector<char> covered(inst.num_faces(), 0);
  double cost = 0, weight = 0;
  for (ViewId v : views) {
    cost += inst.view_cost[v.index()];
    for (FaceId f : inst.faces_of(v))
      if (!covered[f.index()]++) weight += inst.face_weight[f.index()];
  }
  return {cost, inst.coverable_weight() > 0 ? weight / inst.coverable_weight() : 1.0};
}

namespace {
// The reductions are passes over memory (merging rows, dominance, the
// reduced copy and its finalize), so their time grows with the nonzeros:
// this is the estimate a nonzero, above every size measured on the 2-core
// machine (docs/performance.md, "Scaling").
constexpr double kReductionSecondsPerNonzero = 100e-9;

// Why the run goes on unreduced (said, and recorded), empty when it does
// not: the reduced copy lives beside the original, so where it would not fit
// in the memory limit it is skipped rather than die in the allocator or the
// kernel's OOM killer; and where it would take more than half the time
// limit it is skipped rather than leave the solver no time.
std::string reduction_skipped(const Instance& inst, double time_limit) {
  const double need = reduction_bytes(inst), limit = memory_limit_bytes();
  if (need > limit)
    return fmt::format("skipped: the reduced copy would need about {:.0f} MB, above the memory limit of {:.0f} MB",
                       need / 1048576.0, limit / 1048576.0);
  const double seconds = kReductionSecondsPerNonzero * static_cast<double>(inst.nnz());
  if (seconds > 0.5 * time_limit)
    return fmt::format("skipped: reducing {} nonzeros would take about {:.1f} s, more than half the time limit of {} s",
                       inst.nnz(), seconds, time_limit);
  return "";
}
}  // namespace

Solution run_solver(const Instance& inst, const std::string& label, const RunOptions& opt) {
  if (!(opt.rcc > 0 && opt.rcc <= 1)) throw InputError("", "", fmt::format("--rcc {} must be in (0, 1]", opt.rcc));
  if (!(opt.time_limit > 0)) throw InputError("", "", fmt::format("--time-limit {} must be > 0", opt.time_limit));
  const SolverEntry& entry = find_solver(opt.solver);
  ParamSet params = ParamSet::parse(entry.info, opt.params);
  Termination term(opt.time_limit, opt.iteration_limit, opt.target, opt.stop);

  // Reductions keep the problem identical for the target (solvers/reduce.hpp).
  // Constructive baselines (greedy, lambda-greedy, RL) see the original, as
  // the papers run them (and use the adjacency for boundary lengths).
  const bool wanted = opt.reduce && entry.info.caps.reduces;
  const std::string skipped = wanted ? reduction_skipped(inst, opt.time_limit) : "";
  if (!skipped.empty() && opt.verbose) say("reduce: " + skipped + "\n");
  const bool reduce = wanted && skipped.empty();
  Reduction red = reduce ? reduce_instance(inst, opt.rcc) : identity_reduction(inst);
  const Instance& work = red.reduced ? *red.reduced : inst;

  Problem p{work, opt.rcc, 0, opt.seed, opt.verbose};
  p.required = required_weight(work.coverable_weight(), opt.rcc);
  Progress progress(term, opt.verbose);
  if (opt.verbose && red.reduced)
    say(fmt::format("reduce: {} views x {} faces -> {} x {} ({})\n", inst.num_views(), inst.num_coverable(),
                    work.num_views(), work.num_faces(), red.summary));

  Solution sol;
  sol.instance = label;
  sol.instance_fingerprint = inst.fingerprint();
  sol.solver = opt.solver;
  sol.params = params.to_json();
  sol.seed = opt.seed;
  sol.rcc = opt.rcc;
  SolverResult r;
  try {
    Components comps;
    if (reduce && opt.rcc >= 1.0) comps = independent_components(work);
    if (comps.count > 1) {
      r = solve_components(work, comps, p, entry, params, term, opt.verbose);
      if (r.selected.size() > 0) {
        double cost = 0;
        for (ViewId v : r.selected) cost += work.view_cost[v.index()];
        progress.improved(cost, fmt::format("{} components merged", comps.count));
        if (r.lower_bound) progress.bound(*r.lower_bound, "sum of component bounds");
      }
    } else {
      r = entry.make()->solve(p, params, term, progress);
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    r.status = SolveStatus::Error;
    r.extra["error"] = e.what();
  }
  sol.time_s = term.elapsed();
  sol.status = r.status;
  // A run that Ctrl-C ended before its limits says so: its answer is what it
  // had, not what the solver would give (status Feasible or TimeLimit).
  if (opt.stop && opt.stop->load() && !term.timed_out() &&
      (sol.status == SolveStatus::Feasible || sol.status == SolveStatus::TimeLimit))
    sol.status = SolveStatus::Interrupted;
  for (ViewId v : r.selected) sol.selected.push_back(red.original_view(v));
  sol.lower_bound = r.lower_bound;
  sol.bound_proof = r.bound_proof;
  std::vector<double> lifted;  // the multipliers on the original faces
  if (r.multipliers.size() == work.num_faces()) {
    lifted = red.lift_multipliers(inst, r.multipliers);
    attach_certificate(inst, opt.rcc, lifted, sol);
  }
  sol.trace = progress.trace();
  sol.extra = r.extra;
  for (const std::string& w : r.warnings) {
    sol.extra["warnings"].push_back(w);
    if (opt.verbose) say("warning: " + w + "\n");
  }
  if (red.reduced) sol.extra["reduction"] = red.summary;
  if (!skipped.empty()) sol.extra["reduction"] = skipped;
  if (opt.improve && !sol.selected.empty() && sol.status != SolveStatus::Error &&
      sol.status != SolveStatus::Infeasible) {
    CoverState cs(inst);
    for (ViewId v : sol.selected) cs.select(v);
    const double before = cs.cost();
    const double required = required_weight(inst.coverable_weight(), opt.rcc);
    if (cs.covered() >= required) {
      Termination t2(opt.improve_time, -1, -1, opt.stop);
      remove_redundant(cs, required);
      improve_swaps(cs, required, [&] { return t2.stop(); });
      if (cs.cost() < before) {
        sol.extra["improved_from"] = before;
        sol.selected = cs.order();
      }
    }
  }
  // Objective and coverage from the original instance, never from the solver.
  std::tie(sol.objective, sol.coverage) = cost_and_coverage(inst, sol.selected);
  keep_bound_verifiable(inst, lifted, term, sol);
  for (AlternativeAnswer alt : r.alternatives) {
    for (ViewId& v : alt.selected) v = red.original_view(v);
    std::tie(alt.objective, alt.coverage) = cost_and_coverage(inst, alt.selected);
    sol.alternatives.push_back(std::move(alt));
  }
  if (sol.status != SolveStatus::Error && sol.status != SolveStatus::Infeasible && !sol.selected.empty()) {
    Verdict v = verify(inst, sol);
    if (!v.ok) {
      sol.status = SolveStatus::Error;
      sol.extra["verification"] = v.problems;
    }
  }
  return sol;
}

}  // namespace vp
