// Running a campaign: every run in its own child process (`vpbench solve`,
// the very command a user types) with a time and memory limit, so a crash, a
// hang or an out-of-memory becomes a record (CRASH / TIMEOUT / MEMORY) and the
// campaign goes on; every answer is re-checked by the independent verifier in
// this process (INVALID when it fails).
#pragma once
#include <string>
#include <vector>

#include "campaign/campaign.hpp"

namespace vp {

struct CompareOptions {
  std::string output_dir;
  std::string self_exe;           // the vpbench binary the runs execute
  std::string version, commit;    // recorded in every record
  int jobs = 1;                   // runs at once (timings are fairest with 1)
  std::vector<std::string> only;  // run ids: execute just these (emitted jobs), records in shards/
  std::string emit_jobs;          // write one command per pending run here instead of running
  std::string emit_slurm;         // write a Slurm array script here instead of running
  bool quiet = false;
  // Records and solution files without timings, host or dates, and in run-id
  // order: the same campaign gives byte-identical files for any -j.
  bool reproducible = false;
};

struct CompareSummary {
  std::size_t total = 0, skipped = 0, done = 0, failed = 0;
  bool interrupted = false;  // Ctrl-C / SIGTERM: in-flight runs killed, not recorded
};

// Runs (or emits) the campaign's pending runs; returns what happened.
CompareSummary run_campaign(const Campaign& c, const CompareOptions& opt);

// Path of the cached instance of `ci` in the output folder (extracted and
// unit-cost ones) or its own file, and the format to read it in.
std::string instance_path(const CampaignInstance& ci, const std::string& output_dir);
std::string instance_format(const CampaignInstance& ci);

}  // namespace vp
