// Campaigns: instances x solvers x coverage targets x seeds, run isolated,
// verified, and logged as durable JSON-line records (docs/formats.md,
// "vpbench-campaign/1" and "vpbench-record/1").
//
// A campaign file is parsed and expanded into a list of runs, each with a
// stable run id (a hash of what determines its result, not of where files
// live), so a killed campaign resumes, jobs emitted for GNU parallel or Slurm
// write shards that merge into the same records, and reports group by id.
#pragma once
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "visibility/build.hpp"

namespace vp {

// One distinct instance of the campaign: a file read as is, or a mesh/scene
// extracted once into the output folder's cache.
struct CampaignInstance {
  std::string name;
  std::string key;              // stable identity (spec as written + content hash)
  std::string file;             // instance file (Kind::File); resolved path
  std::string format = "auto";  // for files
  bool extract = false;         // true: build from `spec` (mesh or scene)
  bool unit_costs = false;      // files: every view cost 1 (OR-Library "unicost")
  ExtractSpec spec;
  // Extracted and unit-cost instances are written once to the output
  // folder's cache/ (instance_path), files are read where they are.
  bool cached() const { return extract || unit_costs; }
  std::optional<std::vector<double>> rcc;  // per-instance coverage targets
};

struct CampaignSolver {
  std::string label;  // row name in reports (default: solver[, params])
  std::string solver;
  std::vector<std::string> params;  // key=value, one point of the sweep
  bool improve = false;
  bool stochastic = false;           // from the registry: several seeds only when true
  std::optional<double> time_limit;  // this entry's runs only, instead of the campaign's
};

struct Campaign {
  std::string name, description;
  std::string path;  // the campaign file
  std::string hash;  // of the expanded campaign (instances, solvers, limits)
  std::vector<CampaignInstance> instances;
  std::vector<CampaignSolver> solvers;
  std::vector<double> rcc{1.0};
  std::vector<std::uint64_t> seeds{1};
  double time_limit = 60;
  std::int64_t iteration_limit = -1;  // per run, -1 = none (`vpbench solve --iteration-limit`)
  double timeout_grace = 10;          // a run is killed at time_limit * 1.1 + grace
  std::optional<double> memory_limit_mb;
  nlohmann::json tour;               // optional tour stage after each run (docs/formats.md; null: none)
  std::vector<std::string> skipped;  // optional sources that were absent, with the reason
};

struct Run {
  std::string id;            // 16 hex digits
  std::size_t instance = 0;  // index into Campaign::instances
  std::size_t solver = 0;    // index into Campaign::solvers
  double rcc = 1.0;
  std::uint64_t seed = 1;
};

// Campaign and instance names become file names and shell text: 1-100
// letters, digits and . _ - +, not starting with '.' or '-'. unsafe_name says
// why a name breaks that ("" when it does not); safe_name makes a name from a
// file's stem by replacing the other characters with '_'.
std::string unsafe_name(const std::string& name);
std::string safe_name(const std::string& raw);

// Parses and validates a campaign file (InputError with file, JSON position or
// the offending key, and reason). Relative paths are relative to the file.
// A campaign expanding to more than `max_runs` runs is refused (the count is
// computed before anything is expanded: `compare --max-runs`).
inline constexpr std::size_t kDefaultMaxRuns = 100'000;
Campaign read_campaign(const std::string& path, std::size_t max_runs = kDefaultMaxRuns);
Campaign parse_campaign(const std::string& text, const std::string& path, std::size_t max_runs = kDefaultMaxRuns);

// The time limit of a run: its solver entry's, else the campaign's.
double time_limit_of(const Campaign& c, const Run& r);
// The wall time after which a run is killed: time_limit * 1.1 + timeout_grace.
double kill_after_s(const Campaign& c, const Run& r);

// Every run, in the order instances x solvers x rcc x seeds. Deterministic
// solvers (not "stochastic" in the registry) run with the first seed only.
std::vector<Run> expand_runs(const Campaign& c);

}  // namespace vp
