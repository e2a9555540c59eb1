// lambda-greedy and alternating-lambda (Kaba et al. 2017, §5 eq. 3-4, Alg. 1, §6):
// at each step take NBV(lambda), the view maximising f_lambda = A / L^lambda of
// the union with the current coverage, until the rcc target is met.
// alternating-lambda: a greedy first step, then lambda alternates 1, 0, 1, ...
#include <algorithm>

#include "solvers/boundary.hpp"
#include "solvers/coverage.hpp"
#include "core/error.hpp"
#include "solvers/solvers.hpp"

namespace vp {

ParamSpec nbv0_param() {
  return {"nbv0",
          ParamType::String,
          "greedy",
          0,
          0,
          "greedy: NBV(0) is Chvatal's greedy step over all views (the paper's Purely Greedy); paper: Alg. 1 as "
          "written, NBV(0) too only among views overlapping the covered submesh"};
}

bool nbv0_is_paper(const ParamSet& params) {
  const std::string v = params.get_string("nbv0");
  if (v != "greedy" && v != "paper") throw InputError("", "", "--param nbv0=" + v + ": expected greedy or paper");
  return v == "paper";
}

namespace {
SolverResult run_sequence(const Problem& p, const ParamSet& params, Progress& progress,
                          const std::function<double(std::size_t)>& lambda_at, const std::string& name) {
  BoundaryCover bc(p.inst);
  bc.set_overlap_at_zero(nbv0_is_paper(params));
  while (!bc.meets(p.required)) {
    ViewId v = bc.nbv(lambda_at(bc.order().size()));
    if (v.value() < 0) break;
    bc.select(v);
  }
  SolverResult r;
  if (!bc.meets(p.required)) return infeasible(std::move(r));
  CoverState s(p.inst);
  for (ViewId v : bc.order()) s.select(v);
  r.extra["steps"] = bc.order().size();
  if (params.get_bool("prune")) remove_redundant(s, p.required);
  r.selected = s.order();
  r.status = SolveStatus::Feasible;
  progress.improved(s.cost(), name);
  return r;
}

class LambdaGreedy final : public Solver {
 public:
  SolverResult solve(const Problem& p, const ParamSet& params, const Termination&, Progress& progress) override {
    double lambda = params.get_real("lambda");
    return run_sequence(
        p, params, progress, [&](std::size_t) { return lambda; }, "lambda-greedy");
  }
};

class AlternatingLambda final : public Solver {
 public:
  SolverResult solve(const Problem& p, const ParamSet& params, const Termination&, Progress& progress) override {
    double lambda = params.get_real("lambda");
    return run_sequence(
        p, params, progress, [&](std::size_t step) { return step % 2 == 0 ? 0.0 : lambda; }, "alternating-lambda");
  }
};
}  // namespace

// The parameters both lambda baselines take; `lambda` says what lambda is.
static std::vector<ParamSpec> lambda_params(const char* lambda) {
  return {{"lambda", ParamType::Real, "1", 0, 10, lambda},
          {"prune", ParamType::Bool, "true", 0, 1, "remove redundant views after construction"},
          nbv0_param()};
}

SolverEntry lambda_greedy_entry() {
  SolverInfo info{"lambda-greedy",
                  "Kaba's lambda-greedy: maximise A(X)/L(X)^lambda of the union with the covered submesh (Alg. 1); "
                  "lambda = 0 is Chvatal's greedy",
                  "Kaba, Uzunbas & Lim 2017, eq. 3-4 and Alg. 1",
                  lambda_params("boundary-length exponent of eq. 3"),
                  {}};
  return {info, [] { return std::make_unique<LambdaGreedy>(); }};
}

SolverEntry alternating_lambda_entry() {
  SolverInfo info{"alternating-lambda",
                  "Kaba's Alternating-lambda baseline: a greedy first step, then lambda alternates between the "
                  "given value and 0",
                  "Kaba, Uzunbas & Lim 2017, §6",
                  lambda_params("the non-zero lambda of the alternation"),
                  {}};
  return {info, [] { return std::make_unique<AlternatingLambda>(); }};
}

}  // namespace vp
