// Campaign verbs: compare (run or emit), merge (shards -> one result set),
// report (tables and plots).
#include <fmt/format.h>

#include <filesystem>
#include <optional>
#include <unistd.h>

#include <filesystem>

#include "campaign/records.hpp"
#include "core/io.hpp"
#include "campaign/runner.hpp"
#include "cli/commands.hpp"
#include "core/lock.hpp"
#include "core/error.hpp"
#include "report/report.hpp"

namespace vp::cli {

namespace fs = std::filesystem;

std::string self_exe() {
  std::error_code ec;
  auto p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the vpbench binary (/proc/self/exe)");
  return p.string();
}

int compare(const CompareArgs& a) {
  Campaign c = read_campaign(a.campaign, a.max_runs);
  if (a.list) {
    for (const auto& r : expand_runs(c))
      fmt::print("{} {} {} rcc={} seed={}\n", r.id, c.instances[r.instance].name, c.solvers[r.solver].label, r.rcc,
                 r.seed);
    return kExitOk;
  }
  // Without -o the results go to runs/<campaign name>.
  const std::string out = a.output_dir.empty() ? (fs::path("runs") / c.name).string() : a.output_dir;
  if (fs::exists(out) && !fs::is_directory(out)) throw InputError(out, "", "exists and is not a folder");
  const CompareOptions opt{.output_dir = out,
                           .self_exe = self_exe(),
                           .version = vpbench_version(),
                           .commit = vpbench_commit(),
                           .jobs = a.jobs,
                           .only = a.runs,
                           .emit_jobs = a.emit_jobs,
                           .emit_slurm = a.emit_slurm,
                           .quiet = a.quiet,
                           .reproducible = a.reproducible};
  CompareSummary s = run_campaign(c, opt);
  if (s.interrupted) return 130;
  return kExitOk;
}

int merge(const MergeArgs& a) {
  // Merging into a result folder (its results.jsonl) needs the folder to itself.
  namespace fs = std::filesystem;
  const fs::path target_dir = fs::absolute(a.output).parent_path();
  std::optional<FolderLock> lock;
  if (fs::exists(target_dir / "campaign.json")) lock.emplace(target_dir.string(), FolderLock::Mode::Exclusive);
  auto recs = merge_records(a.inputs);
  write_records(recs, a.output);
  fmt::print(stderr, "merge: {} records -> {}\n", recs.size(), a.output);
  return kExitOk;
}

int report(const ReportArgs& a) {
  const ReportOptions opt{.results = a.results,
                          .output_dir = a.output_dir,
                          .optima = a.optima,
                          .reference = a.reference,
                          .plots = !a.no_plots,
                          .quiet = a.quiet,
                          .format = a.format};
  const bool running = std::filesystem::is_directory(a.results) && FolderLock::busy(a.results);
  ReportSummary s = write_report(opt);
  if (running)
    s.warnings.push_back(
        fmt::format("{} is still being written by a running campaign: the report has the complete "
                    "records so far",
                    a.results));
  if (!a.quiet) {
    for (const auto& w : s.warnings) fmt::print(stderr, "report: warning: {}\n", w);
    fmt::print(stderr, "report: wrote {} files; start with {}/report.md\n", s.files.size(), a.output_dir);
  }
  return kExitOk;
}

int export_cmd(const ExportArgs& a) {
  check_output_path(a.sqlite);
  const ExportCounts c = export_sqlite(a.results, a.sqlite);
  if (!a.quiet)
    fmt::print(stderr, "export: {} runs, {} trace points, {} instances -> {}\n", c.runs, c.trace_points, c.instances,
               a.sqlite);
  return kExitOk;
}

}  // namespace vp::cli
