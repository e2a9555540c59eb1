// A solution record: what a solver answered, in one shape for every solver
// (docs/formats.md, "vpbench-solution/1").
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/ids.hpp"

namespace vp {

// What the solve established (kept apart from "did the call work", HiGHS-style).
// Interrupted: stopped by Ctrl-C / SIGTERM before its limits, with the best
// (verified) cover found so far.
enum class SolveStatus { Optimal, Feasible, Infeasible, TimeLimit, Interrupted, Error };
std::string to_string(SolveStatus s);
SolveStatus parse_solve_status(const std::string& s);

struct TracePoint {
  double time_s;
  double objective;             // best feasible so far (NaN when none)
  std::optional<double> bound;  // best lower bound so far
};

// What proves a lower bound that can be checked without the solver: Lagrangian
// multipliers u >= 0 of the coverage rows, one per face (sparse: the faces
// with u_i > 0). Any such u gives the bound (Lagrangian relaxation of the
// coverage rows, x in [0,1]):
//   L(u) = sum_j min(0, c_j - sum_{i in S_j} u_i) + min { u^T y : a^T y >= R, 0 <= y <= 1 }
// with R the verifier's coverage target (solution/verify.hpp); at rcc = 1
// every y_i = 1 and the second term is sum_i u_i. For an LP dual solution
// (sum_{i in S_j} u_i <= c_j) it is the LP bound. Rounded up for integral costs.
struct BoundCertificate {
  std::vector<std::pair<FaceId, double>> multipliers;
  double value = 0;  // L(u) as the solver computed it (before rounding)
};

// Another answer of the same run, verified like `selected` but kept apart
// from it: the RL agents' best cover met during training (Kaba et al. 2017,
// the anytime answer beside the policy's plan), with the time it was found.
struct AlternativeAnswer {
  std::string name;  // "best_during_training"
  std::vector<ViewId> selected;
  double objective = 0;  // the claims the verifier checks, as for the answer
  double coverage = 0;
  double time_s = 0;  // when the solver found it
};

struct Solution {
  std::string instance;  // instance name or path
  std::string instance_fingerprint;
  std::string solver;
  nlohmann::json params = nlohmann::json::object();
  std::uint64_t seed = 0;
  SolveStatus status = SolveStatus::Error;
  std::vector<ViewId> selected;  // in selection order
  double objective = 0;          // sum of costs of `selected`
  double coverage = 0;           // covered fraction of the coverable weight
  double rcc = 1.0;
  std::optional<double> lower_bound;
  std::optional<BoundCertificate> certificate;  // proves lower_bound up to its value (rounded up)
  // What proves lower_bound beyond the certificate: "" when the certificate
  // alone does, else the search that proved it (e.g. "sat (CaDiCaL)",
  // "branch-and-cut (CBC)"); such proofs are re-proved in the tests.
  std::string bound_proof;
  double time_s = 0;
  std::vector<TracePoint> trace;  // of `selected` only
  std::vector<AlternativeAnswer> alternatives;
  nlohmann::json extra = nlohmann::json::object();  // solver-specific fields (e.g. learning_curve)
};

nlohmann::json to_json(const Solution& s);
Solution solution_from_json(const nlohmann::json& j, const std::string& source);
void write_solution(const Solution& s, const std::string& path);
Solution read_solution(const std::string& path);

// Zeroes what measures the run rather than the answer: time_s, the trace's
// and the alternatives' times, the solver's `timing` object and the
// execution's `warnings` (docs/formats.md). Two runs with the same seed and
// an iteration (not time) limit then write byte-identical files.
void drop_measurements(Solution& s);

}  // namespace vp
