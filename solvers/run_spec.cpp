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
  };
  return fields;
}

namespace {

using Argv = std::vector<std::string>;

// One field's flags, by its type: a value that differs from its default (or
// an `always` one), each value of a list, a flag for a non-default bool.
void append_flags(const RunField& f, const std::string& v, const std::string& def, Argv& out) {
  if (v != def || (f.always && !v.empty())) out.insert(out.end(), {f.flag, v});
}
void append_flags(const RunField& f, const Argv& v, const Argv&, Argv& out) {
  for (const auto& x : v) out.insert(out.end(), {f.flag, x});
}
void append_flags(const RunField& f, bool v, bool def, Argv& out) {
  if (v != def) out.push_back(f.flag);
}
template <class Number>
void append_flags(const RunField& f, Number v, Number def, Argv& out) {
  if (v != def || f.always) out.insert(out.end(), {f.flag, fmt::format("{}", v)});
}

}  // namespace

std::vector<std::string> to_argv(const RunSpec& spec) {
  const RunSpec defaults{};
  Argv out;
  for (const auto& f : run_fields())
    std::visit([&](auto member) { append_flags(f, spec.*member, defaults.*member, out); }, f.member);
  return out;
}

}  // namespace vp
