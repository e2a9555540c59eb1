// Reports of campaign results: Markdown and CSV tables in the papers' layout
// (Kaba Table 1: rows solvers, columns instances, cells best / mean views;
// optimum or best bound and gaps; times; OR-Library gaps to best-known values)
// and PNG plots drawn by gnuplot (Kaba Fig. 6 learning curves, Fig. 7 views
// versus RCC, quality versus time, views per instance).
#pragma once
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace vp {

struct ReportOptions {
  std::string results;  // result folder (or a .jsonl file)
  std::string output_dir;
  std::string optima;     // TSV with columns instance and best_known (OR-Library OPTIMA.tsv)
  std::string reference;  // REFERENCE.tsv of an instance suite (campaign/reference.hpp)
  bool plots = true;
  bool quiet = false;
  std::string format = "md";  // tables also as "tex" (report-tables.tex) or "csv" (tables/*.csv)
};

struct ReportSummary {
  std::vector<std::string> files;  // written, in order
  std::vector<std::string> warnings;
};

ReportSummary write_report(const ReportOptions& opt);

// The records of a result folder (or .jsonl file) as an SQLite database, in
// the manner of OMPL's benchmark database: tables runs (every scalar of a
// record, params as k=v;k=v and as JSON, the training best), traces (run_id,
// time_s, objective, bound: each answered run's trace from its solution
// file) and instances (name, fingerprint, runs). Written to a temporary file
// beside `db` and renamed, so no half-written database is left. Returns the
// counts of rows written to runs and traces.
struct ExportCounts {
  std::size_t runs = 0, trace_points = 0, instances = 0;
};
ExportCounts export_sqlite(const std::string& results, const std::string& db);

// Runs gnuplot on `script` in `dir` (the script's relative file names resolve
// there; gnuplot's notes go to dir/gnuplot.log), killed after 120 s. Returns
// its exit code: 127 when gnuplot is not installed, -1 when a signal ended it.
int run_gnuplot(const std::string& script, const std::string& dir);

}  // namespace vp
