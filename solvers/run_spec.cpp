#include "solvers/run_spec.hpp"

#include <fmt/format.h>

namespace vp {

const std::vector<RunField>& run_fields() {
  static const std::vector<RunField> fields = {
      {"--solver", "Solver name (see `vpbench solvers`)", &RunSpec::solver, false, true, true},
      {"--param", "Solver parameter key=value (repeatable)", &RunSpec::params},
      {"--rcc", "Relative coverage criterion in (0, 1] (Kaba §5.1)", &RunSpec::rcc, false, false, true},
      {"--time-limit", "Seconds", &RunSpec::time_limit, false, false, true},
      {"--iteration-limit", "Solver iterations (-1 = none)", &RunSpec::iteration_limit},
      {"--target", "Stop once an objective <= this is found (-1 = none)", &RunSpec::target},
      {"--seed", "Random seed", &RunSpec::seed, false, false, true},
      {"--no-reduce", "Skip the exact instance reductions", &RunSpec::reduce, true},
      {"--improve", "Afterwards: remove redundant views, then 2-for-1 swaps (any solver)", &RunSpec::improve},
      {"--load-model", "RL agents: start from these trained weights (resumes training)", &RunSpec::load_model},
      {"--save-model", "RL agents: save the trained weights here", &RunSpec::save_model},
  };
  return fields;
}

namespace {

struct FlagWriter {
  const RunField& f;
  const RunSpec& spec;
  std::vector<std::string>& out;
  const RunSpec defaults{};

  void operator()(std::string RunSpec::*m) const {
    if (spec.*m != defaults.*m || (f.always && !(spec.*m).empty())) out.insert(out.end(), {f.flag, spec.*m});
  }
  void operator()(std::vector<std::string> RunSpec::*m) const {
    for (const auto& v : spec.*m) out.insert(out.end(), {f.flag, v});
  }
  void operator()(bool RunSpec::*m) const {
    if (spec.*m != defaults.*m) out.push_back(f.flag);  // a flag states the non-default value
  }
  template <class T>
  void operator()(T RunSpec::*m) const {
    if (spec.*m != defaults.*m || f.always) out.insert(out.end(), {f.flag, fmt::format("{}", spec.*m)});
  }
};

}  // namespace

std::vector<std::string> to_argv(const RunSpec& spec) {
  std::vector<std::string> out;
  for (const auto& f : run_fields()) std::visit(FlagWriter{f, spec, out}, f.member);
  return out;
}

}  // namespace vp
