// A campaign's pending runs written out as jobs instead of run here: one
// shell command per run (for GNU parallel) or a Slurm job array. Each job is
// `vpbench compare CAMPAIGN -o DIR --run ID`, writing its record to
// DIR/shards/ID.jsonl; `vpbench merge` combines them afterwards.
#pragma once
#include <vector>

#include "campaign/campaign.hpp"
#include "campaign/runner.hpp"

namespace vp {

// Writes opt.emit_jobs and/or opt.emit_slurm (atomically, every path quoted;
// a path holding control characters is an InputError).
void emit_jobs(const Campaign& c, const CompareOptions& opt, const std::vector<Run>& pending);

}  // namespace vp
