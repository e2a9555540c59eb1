// One definition of a run: what a user sets on `vpbench solve`, what a
// campaign passes to the `vpbench solve` child of each run, and what the
// solver framework (run_solver) reads. The table run_fields() is the single
// list of the options: the CLI registers its flags from it and to_argv()
// writes a spec back as flags, so adding a run option is one member, one row
// here and its test.
#pragma once
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace vp {

struct RunSpec {
  std::string solver;
  std::vector<std::string> params;  // key=value, parsed by the solver's ParamSet
  double rcc = 1.0;                 // relative coverage criterion (Kaba §5.1)
  double time_limit = 60;
  std::int64_t iteration_limit = -1;
  double target = -1;
  std::uint64_t seed = 1;
  bool reduce = true;
  // The shared local-improvement pass after any solver: redundant views
  // removed, then 2-for-1 swaps (solvers/coverage.hpp).
  bool improve = false;
};

using RunMember = std::variant<std::string RunSpec::*, std::vector<std::string> RunSpec::*, double RunSpec::*,
                               std::int64_t RunSpec::*, std::uint64_t RunSpec::*, bool RunSpec::*>;

struct RunField {
  const char* flag;  // the long option, "--time-limit"
  const char* help;
  RunMember member;
  bool negated = false;  // a flag that sets a true-by-default member to false ("--no-reduce")
  bool required = false;
  bool always = false;  // to_argv writes it even at its default (command lines that say what ran)
};

const std::vector<RunField>& run_fields();

// The flags that make `vpbench solve` run this spec: every field that differs
// from RunSpec{} and every `always` one, in the table's order.
std::vector<std::string> to_argv(const RunSpec& spec);

}  // namespace vp
