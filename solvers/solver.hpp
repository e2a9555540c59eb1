// The solver framework (in the manner of OMPL's planners):
// a solver is registered by name with a factory, self-describing typed
// parameters and capability flags; it sees only a Problem (instance + coverage
// target) and a Termination object, never meshes or Embree.
//
//   min  sum_j c_j x_j
//   s.t. sum_i a_i [exists j in x covering i] >= rcc * A_coverable,  x in {0,1}^n
#pragma once
#include "solvers/run_spec.hpp"
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "instance/instance.hpp"
#include "solution/solution.hpp"

namespace vp {

enum class ParamType { Int, Real, Bool, String, RealList };
std::string to_string(ParamType t);

// A String parameter that names a file: the CLI checks an Output path can be
// written before any work (a typo costs nothing), an Input one exists.
enum class FileRole { None, Input, Output };

struct ParamSpec {
  std::string name;
  ParamType type;
  std::string default_value;
  double min = -1e300, max = 1e300;  // for Int, Real, and every entry of RealList
  std::string help;
  FileRole file = FileRole::None;
};

struct Capabilities {
  bool proves_optimality = false;
  bool lower_bound = false;
  bool anytime = false;     // improves with time; honours the time limit mid-run
  bool stochastic = false;  // the seed matters
  bool reduces = false;     // solved on the exactly reduced instance (solvers/reduce.hpp)
  bool learns = false;      // trains (RL agents): a learning curve, model files (load_model / save_model)
};

struct SolverInfo {
  std::string name;
  std::string summary;
  std::string citation;
  std::vector<ParamSpec> params;
  Capabilities caps;
};

// Typed, validated parameter values of one run.
class ParamSet {
 public:
  // Parses "key=value" strings against `info`; unknown keys, wrong types and
  // values outside the range are InputErrors.
  static ParamSet parse(const SolverInfo& info, const std::vector<std::string>& kv);
  std::int64_t get_int(const std::string& name) const;
  double get_real(const std::string& name) const;
  bool get_bool(const std::string& name) const;
  const std::string& get_string(const std::string& name) const;
  std::vector<double> get_list(const std::string& name) const;
  nlohmann::json to_json() const;  // every parameter with its effective value

 private:
  const ParamSpec& spec(const std::string& name, ParamType t) const;
  std::vector<ParamSpec> specs_;
  std::map<std::string, std::string> values_;
};

// Termination is an object that composes time, iterations, a target objective
// and an external stop flag (Ctrl-C), like ompl::base::PlannerTerminationCondition.
class Termination {
 public:
  Termination(double time_limit_s, std::int64_t iteration_limit = -1, double target_objective = -1,
              const std::atomic<bool>* external_stop = nullptr);
  bool stop() const;  // time is up or an external stop
  bool iteration_exhausted(std::int64_t it) const { return iteration_limit_ >= 0 && it >= iteration_limit_; }
  // Every limit at once, for an anytime loop at iteration `it` whose best
  // objective so far is `best`: time, Ctrl-C, iterations, target.
  bool done(std::int64_t it, double best) const { return stop() || iteration_exhausted(it) || target_reached(best); }
  bool target_reached(double objective) const { return target_ >= 0 && objective <= target_ + 1e-9; }
  double elapsed() const;
  double remaining() const;  // seconds, >= 0
  double time_limit() const { return time_limit_; }
  bool timed_out() const;  // stop() because of the clock
  std::int64_t iteration_limit() const { return iteration_limit_; }
  const std::atomic<bool>* external() const { return external_; }

 private:
  std::chrono::steady_clock::time_point start_;
  double time_limit_;
  std::int64_t iteration_limit_;
  double target_;
  const std::atomic<bool>* external_;
};

// What solvers see. Weights and costs come from the instance; `required` is the
// coverage target in weight units.
struct Problem {
  const Instance& inst;
  double rcc = 1.0;
  double required = 0;  // rcc * coverable weight, less the tolerance of verify
  std::uint64_t seed = 1;
  bool verbose = false;  // progress lines on stderr
};

// Anytime progress: the (time, best objective, bound) trace and a progress table
// on stderr (time, upper bound, lower bound, gap, comment), the same for all solvers.
class Progress {
 public:
  Progress(const Termination& t, bool verbose) : term_(t), verbose_(verbose) {}
  void improved(double objective, const std::string& comment = "");
  void bound(double lower_bound, const std::string& comment = "");
  // A line with the current state when nothing was printed for
  // kHeartbeatSeconds (verbose runs only): long searches are never silent.
  // Cheap enough to call every iteration.
  void heartbeat(const std::string& comment);
  // A line now (verbose runs only) that leaves the trace alone: news of an
  // alternative answer, which is not the answer the trace follows.
  void note(const std::string& comment);
  static constexpr double kHeartbeatSeconds = 2.0;
  const std::vector<TracePoint>& trace() const { return trace_; }
  double best() const { return best_; }
  std::optional<double> best_bound() const { return bound_; }

 private:
  void print(const std::string& comment);
  const Termination& term_;
  bool verbose_;
  double last_print_ = 0;
  double best_ = std::numeric_limits<double>::infinity();
  std::optional<double> bound_;
  std::vector<TracePoint> trace_;
};

struct SolverResult {
  SolveStatus status = SolveStatus::Error;
  std::vector<ViewId> selected;  // in selection order
  std::optional<double> lower_bound;
  // Lagrangian multipliers u >= 0 by face of the solver's instance (empty:
  // none) that certify lower_bound or part of it (solution.hpp,
  // BoundCertificate); run_solver maps them to the original faces.
  std::vector<double> multipliers;
  std::string bound_proof;  // the search that proves lower_bound beyond L(u); "" when L(u) does
  // Other answers (name, views, time found); run_solver computes their
  // objective and coverage from the instance and verifies them.
  std::vector<AlternativeAnswer> alternatives;
  // What went wrong without ending the run (a library's process that died and
  // was run again): said on stderr and kept in the solution's extra and the
  // record's message.
  std::vector<std::string> warnings;
  nlohmann::json extra = nlohmann::json::object();
};

// r with status Infeasible: the target cannot be covered.
inline SolverResult infeasible(SolverResult r = {}) {
  r.status = SolveStatus::Infeasible;
  return r;
}

class Solver {
 public:
  virtual ~Solver() = default;
  virtual SolverResult solve(const Problem& p, const ParamSet& params, const Termination& term, Progress& progress) = 0;
};

struct SolverEntry {
  SolverInfo info;
  std::function<std::unique_ptr<Solver>()> make;
};

// Every solver, in registration order (solvers/registry.cpp: one line each).
const std::vector<SolverEntry>& solver_registry();
const SolverEntry& find_solver(const std::string& name);  // InputError when unknown

// One complete run: parameter parsing, exact reductions, the solver, mapping
// back to original ids, objective and coverage, and the independent verifier.
// The spec is what a user or a campaign sets (solvers/run_spec.hpp); the
// rest belongs to the calling process.
struct RunOptions : RunSpec {
  bool verbose = false;
  const std::atomic<bool>* stop = nullptr;
  double improve_time = 5.0;  // seconds for the --improve pass
};
Solution run_solver(const Instance& inst, const std::string& instance_label, const RunOptions& opt);

// A bound that its certificate (multipliers u on the original faces) does
// not prove, and that no search proof backs, is lowered to what u proves.
// Such a bound was proven on the reduced instance, or summed over its
// components each rounded up, from multipliers that lifting to the original
// weakens where they are not dual feasible (an LP that Ipopt stopped early):
// true, but not checkable. The claim stays in extra.bound_not_certified, and
// an optimality that the lowered bound no longer shows is not claimed.
void keep_bound_verifiable(const Instance& inst, const std::vector<double>& u, const Termination& term, Solution& sol);

}  // namespace vp
