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
  std::string results;       // result folder (or a .jsonl file)
  std::string output_dir;
  std::string optima;        // TSV with columns instance and best_known (OR-Library OPTIMA.tsv)
  std::string reference;     // REFERENCE.tsv of an instance suite (campaign/reference.hpp)
  bool plots = true;
  bool quiet = false;
};

struct ReportSummary {
  std::vector<std::string> files;  // written, in order
  std::vector<std::string> warnings;
};

ReportSummary write_report(const ReportOptions& opt);

// Is the status an answer that holds (verified, target met)?
bool answered(const std::string& status);

}  // namespace vp
