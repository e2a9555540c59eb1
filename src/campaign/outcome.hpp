// The record of one campaign run ("vpbench-record/1", docs/formats.md): how
// the run's process ended, classified into a status, and — when it wrote a
// solution — the independent verifier's figures, never the solver's claims.
#pragma once
#include <nlohmann/json.hpp>

#include <string>

#include "campaign/campaign.hpp"
#include "instance/instance.hpp"
#include "solution/solution.hpp"

namespace vp {

// What the runner knows of a run's process when it has ended.
struct RunExit {
  int wstatus = 0;     // as wait4 reports it
  std::string killed;  // "TIMEOUT" / "MEMORY" when the runner ended it, else empty
  double wall_s = 0;
  double peak_mb = 0;  // the larger of the polled group RSS and wait4's maxrss
};

// Where a record's run executed.
struct RecordContext {
  std::string host, version, commit;
  std::string machine;  // CPU model and core count, for the report's header
};

// The record with every field present, status ERROR, nothing verified yet.
nlohmann::json new_record(const Campaign& c, const Run& r, const RecordContext& ctx, const RunExit& e,
                          const std::string& log_rel);

// Sets status and message from how the process ended. Returns true when it
// ended normally and its solution file is to be read and verified.
bool classify_exit(nlohmann::json& rec, const Campaign& c, const RunExit& e, const std::string& log,
                   const std::string& solution);

// The verified answer: objective, coverage, bound and status from `verify`
// (INVALID when verification fails), the RL agents' training best verified alike.
void add_verified_answer(nlohmann::json& rec, const Instance& inst, const Solution& sol,
                         const std::string& solution_rel);

// Clears what measures the execution rather than the outcome (times, memory,
// host, date): `--reproducible` records are byte-identical across runs and -j.
void scrub_execution_fields(nlohmann::json& rec);

// The file's last non-empty line (a failed command's reason, in its log).
std::string last_line(const std::string& path);

}  // namespace vp
