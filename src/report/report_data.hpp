// Inside the report: the records of a result set arranged by instance, solver
// label and rcc, which the tables (report.cpp) and the plots (plots.cpp)
// both read. Not a public interface.
#pragma once
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "report/report.hpp"
#include "solution/solution.hpp"

namespace vp::report {

struct Cell {
  std::vector<double> objective, time_s, time_to_best;  // of the answered runs
  std::vector<std::string> failures;                    // statuses of the others
  std::vector<nlohmann::json> records;
};

// Keys in first-appearance order, so tables follow the campaign's order.
struct Ordered {
  std::vector<std::string> items;
  std::set<std::string> seen;
  void add(const std::string& s) {
    if (seen.insert(s).second) items.push_back(s);
  }
};

// Per (instance, rcc): the proven optimum, else the best bound, and the best
// answer any solver found.
struct Ref {
  double best = INFINITY, bound = -INFINITY;
  bool optimal = false;
};

struct Table {
  std::vector<nlohmann::json> records;
  Ordered instances, labels;
  std::set<double> rccs;
  std::map<std::tuple<std::string, std::string, double>, Cell> cells;  // (instance, label, rcc)
  std::map<std::string, std::string> solver_of;                        // label -> solver
  std::map<std::pair<std::string, double>, Ref> refs;

  const Cell* cell(const std::string& instance, const std::string& label, double rcc) const;
  const Ref* ref(const std::string& instance, double rcc) const;
};

Table collect(std::vector<nlohmann::json> records);

// Files written into the report folder, in order.
struct Output {
  std::filesystem::path dir;
  ReportSummary& sum;
  void emit(const std::string& name, const std::string& content);
};

// The folder a result set's relative paths resolve from: the folder itself,
// or the folder of a .jsonl file.
std::filesystem::path results_dir_of(const std::string& results);
// The solution file a record names, when it is a regular file that reads.
std::optional<Solution> solution_of_record(const nlohmann::json& record, const std::filesystem::path& results_dir);

std::string num(double x);  // "7", or "7.25"
// The scalar fields of a record, in runs.csv's (and the SQLite runs table's)
// column order; and its parameters as k=v;k=v.
const std::vector<const char*>& record_scalars();
std::string params_text(const nlohmann::json& record);

// The suffix of the label of the RL agents' training-best rows.
inline constexpr const char* kTrainingBest = " (best in training)";
bool is_training_best(const std::string& label);

double mean(const std::vector<double>& v);   // NaN when empty
double stdev(const std::vector<double>& v);  // sample standard deviation; NaN below two values
double best_of(const Cell& c);               // NaN when no answer
std::string csv_field(const std::string& s);
std::string rcc_text(double r);
std::string gp_quote(const std::string& s);  // a gnuplot string

// Every Markdown table of report.md (under the heading before it) as LaTeX
// booktabs tables, or as CSV files named tables/NN-heading.csv.
std::string tables_tex(const std::string& md);
std::vector<std::pair<std::string, std::string>> tables_csv(const std::string& md);

// The plots (PNG through gnuplot, with their .dat and .gp kept) and the
// Markdown section that shows them.
std::string write_plots(const Table& t, const std::filesystem::path& results_dir, Output& out);

}  // namespace vp::report
