// The vpbench verbs, one function each; main.cpp (the only CLI11 translation
// unit) parses options into these structs. Each returns an exit status
// (docs/cli.md) and throws InputError for bad input.
#pragma once
#include "solvers/run_spec.hpp"
#include <cstdint>
#include <string>
#include <vector>

namespace vp::cli {

// The version and the commit the binary was built from (version.cpp, stamped at build time).
const char* vpbench_version();
const char* vpbench_commit();
// This very binary (/proc/self/exe): what emitted jobs and campaign runs execute.
std::string self_exe();

struct SceneArgs {
  std::string name, output;
  std::string up = "z";  // the written file's up axis (the scene turned from z to it)
  double detail = 1.0;
  std::uint64_t seed = 1;
  bool ascii = false;
};
int scene(const SceneArgs& a);
int scenes();

struct ExtractArgs {
  std::string mesh;  // mesh file, or empty with scene set
  std::string scene;
  double detail = 1.0;
  std::uint64_t scene_seed = 1;
  std::string views;  // generator spec; empty = the scene's default / sphere:300
  std::string up;     // the scene's up axis, added to the generator; empty = z
  std::string camera;
  std::string sampling = "faces";
  int samples = 1;
  double min_fraction = 0.5;
  int min_hits = 1;
  double min_clearance = -1;
  bool keep_inside = false;
  int threads = 0;
  std::string output;
  bool quiet = false;
  std::string shard;       // "I/N": only that share of the candidate views (a partial instance for join)
  std::size_t shards = 0;  // with emit_jobs / emit_slurm: the shard jobs of a split extraction
  std::string emit_jobs, emit_slurm;
};
int extract(const ExtractArgs& a);

struct JoinArgs {
  std::vector<std::string> parts;
  std::string output;
  bool quiet = false;
};
int join(const JoinArgs& a);

struct InfoArgs {
  std::string instance, format = "auto";
  bool json = false;
  bool reductions = false;
  double rcc = 1.0;
};
int info(const InfoArgs& a);

struct ConvertArgs {
  std::string input, output, to, from = "auto";
  double rcc = 1.0;
  bool rcc_given = false;
};
int convert(const ConvertArgs& a);

struct SolveArgs {
  std::string instance, format = "auto", output;
  RunSpec run;  // its options are registered from run_fields()
  bool quiet = false;
  std::string learning_log;
  bool reproducible = false;
};
int solve(const SolveArgs& a);
int solvers(bool json);

struct VerifyArgs {
  std::string instance, solution, format = "auto";
  bool quiet = false;
};
int verify(const VerifyArgs& a);

struct RenderArgs {
  std::string instance, solution, output, ply, eye, tour, format = "auto", up;
  int width = 800, height = 600;
  bool overlap = false, no_cameras = false, no_caption = false;
};
int render(const RenderArgs& a);

struct DemoArgs {
  std::string scene = "knot";
  std::string output_dir = "vpbench-demo";
  double time_limit = 3.0;
};
int demo(const DemoArgs& a);

struct CompareArgs {
  std::string campaign, output_dir, emit_jobs, emit_slurm;
  std::vector<std::string> runs;
  int jobs = 1;
  std::size_t max_runs = 100'000;
  bool quiet = false, list = false, reproducible = false;
};
int compare(const CompareArgs& a);

struct ReportArgs {
  std::string results, output_dir, optima, reference, format = "md";
  bool no_plots = false, quiet = false;
};
int report(const ReportArgs& a);

struct ExportArgs {
  std::string results, sqlite;
  bool quiet = false;
};
int export_cmd(const ExportArgs& a);

struct SuiteBuildArgs {
  std::string suite, output_dir, reference;
};
int suite_build(const SuiteBuildArgs& a);

struct SuiteReferenceArgs {
  std::vector<std::string> results;
  std::string output;
  std::string base;  // an earlier REFERENCE.tsv that the records bring up to date
};
int suite_reference(const SuiteReferenceArgs& a);

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string output;
};
int merge(const MergeArgs& a);

struct TourArgs {
  std::string instance, solution, output, format = "auto";
  std::string space = "aerial", planner = "prmstar", start = "auto", objective = "minmax";
  int robots = 1;
  bool closed = false, quiet = false;
  double safety_radius = 0, padding = 0.1, query_time = 2, total_time = 600;
  double cell = 0, height_limit = -1, step = -1;
  std::size_t samples = 1500;
  std::uint32_t seed = 1;
  bool reproducible = false;
};
int tour(const TourArgs& a);

struct EvaluateArgs {
  std::string tour, instance, output_dir;
  double speed = 1, dwell = 0, budget = -1, metres_per_unit = 1;
  bool no_plot = false;
};
int evaluate(const EvaluateArgs& a);

struct ExploreArgs {
  std::string source, scene, output, utility, robots = "1", strategy = "coordinated", start, coordination = "bin";
  double budget = 400, metres_per_unit = 1, density = 0.5, voxel = 4, detail = 1;
  double A = -1, B = -1, C = -1;
  std::uint64_t seed = 1, scene_seed = 1;
  int max_evals = 30, width = 1000;
  bool quiet = false, no_plot = false;
};
int explore_cmd(const ExploreArgs& a);
int tune_utility_cmd(const ExploreArgs& a);

struct RenderMapArgs {
  std::vector<std::string> runs;
  std::string output;
  int width = 1000;
};
int render_map_cmd(const RenderMapArgs& a);

}  // namespace vp::cli
