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
};

struct ReportSummary {
  std::vector<std::string> files;  // written, in order
  std::vector<std::string> warnings;
};

ReportSummary write_report(const ReportOptions& opt);

// Runs gnuplot on `script` in `dir` (the script's relative file names resolve
// there; gnuplot's notes go to dir/gnuplot.log), killed after 120 s. Returns
// its exit code: 127 when gnuplot is not installed, -1 when a signal ended it.
int run_gnuplot(const std::string& script, const std::string& dir);

}  // namespace vp
