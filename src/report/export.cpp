// vpbench export --sqlite: the records, traces and instances of a result set
// as SQLite tables (report.hpp, export_sqlite).
#include <fmt/format.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <unistd.h>

#include "campaign/records.hpp"
#include "core/error.hpp"
#include "report/report.hpp"
#include "report/report_data.hpp"
#include "solution/solution.hpp"

namespace vp {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// One open database and its statements, closed on every path out.
class Db {
 public:
  explicit Db(const std::string& path) : path_(path) {
    if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) fail("cannot open");
  }
  ~Db() {
    for (sqlite3_stmt* s : statements_) sqlite3_finalize(s);
    sqlite3_close(db_);
  }
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string why = err ? err : "unknown error";
      sqlite3_free(err);
      throw InputError(path_, "", fmt::format("SQLite: {} (in: {})", why, sql.substr(0, 80)));
    }
  }
  sqlite3_stmt* prepare(const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) fail("cannot prepare " + sql);
    statements_.push_back(s);
    return s;
  }
  void step(sqlite3_stmt* s) {
    if (sqlite3_step(s) != SQLITE_DONE) fail("cannot insert");
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
  }
  [[noreturn]] void fail(const std::string& what) {
    throw InputError(path_, "", fmt::format("SQLite: {}: {}", what, sqlite3_errmsg(db_)));
  }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  std::vector<sqlite3_stmt*> statements_;
};

// A JSON scalar bound as SQLite's own type (null, integer, real, text). Not
// named bind: argument-dependent lookup would find std::bind for a json.
void bind_value(sqlite3_stmt* s, int k, const json& v) {
  if (v.is_null())
    sqlite3_bind_null(s, k);
  else if (v.is_boolean())
    sqlite3_bind_int(s, k, v.get<bool>() ? 1 : 0);
  else if (v.is_number_integer())
    sqlite3_bind_int64(
        s, k, v.is_number_unsigned() ? static_cast<sqlite3_int64>(v.get<std::uint64_t>()) : v.get<std::int64_t>());
  else if (v.is_number())
    sqlite3_bind_double(s, k, v.get<double>());
  else {
    const std::string text = v.is_string() ? v.get<std::string>() : v.dump();
    sqlite3_bind_text(s, k, text.c_str(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
  }
}

void create_tables(Db& db) {
  // Column names quoted: "commit" is an SQL keyword.
  std::string cols;
  for (const char* k : report::record_scalars())
    cols += fmt::format("\"{}\"{}, ", k, k == std::string("run_id") ? " TEXT PRIMARY KEY" : "");
  db.exec("CREATE TABLE runs (" + cols +
          "params TEXT, params_json TEXT, training_best_objective REAL, training_best_views INTEGER, "
          "training_best_time_s REAL)");
  db.exec("CREATE TABLE traces (run_id TEXT REFERENCES runs(run_id), time_s REAL, objective REAL, bound REAL)");
  db.exec("CREATE TABLE instances (instance TEXT, fingerprint TEXT, runs INTEGER)");
}

std::size_t insert_runs(Db& db, const std::vector<json>& recs) {
  const auto& keys = report::record_scalars();
  std::string marks;
  for (std::size_t k = 0; k < keys.size() + 5; ++k) marks += k ? ", ?" : "?";
  sqlite3_stmt* s = db.prepare("INSERT INTO runs VALUES (" + marks + ")");
  for (const json& r : recs) {
    int k = 1;
    for (const char* key : keys) bind_value(s, k++, r.contains(key) ? r[key] : json());
    bind_value(s, k++, report::params_text(r));
    bind_value(s, k++, r.value("params", json::object()).dump());
    const json best = r.contains("best_during_training") && r["best_during_training"].is_object()
                          ? r["best_during_training"]
                          : json::object();
    for (const char* key : {"objective", "views", "time_s"})
      bind_value(s, k++, best.contains(key) ? best[key] : json());
    db.step(s);
  }
  return recs.size();
}

// Each answered run's trace, from the solution file its record names
// (skipped where the file is gone or does not read).
std::size_t insert_traces(Db& db, const std::vector<json>& recs, const fs::path& results_dir) {
  sqlite3_stmt* s = db.prepare("INSERT INTO traces VALUES (?, ?, ?, ?)");
  std::size_t n = 0;
  for (const json& r : recs) {
    const std::optional<Solution> sol = report::solution_of_record(r, results_dir);
    if (!sol) continue;
    for (const TracePoint& tp : sol->trace) {
      bind_value(s, 1, r["run_id"]);
      bind_value(s, 2, std::isfinite(tp.time_s) ? json(tp.time_s) : json());
      bind_value(s, 3, std::isfinite(tp.objective) ? json(tp.objective) : json());
      bind_value(s, 4, tp.bound && std::isfinite(*tp.bound) ? json(*tp.bound) : json());
      db.step(s);
      ++n;
    }
  }
  return n;
}

std::size_t insert_instances(Db& db, const std::vector<json>& recs) {
  std::map<std::pair<std::string, std::string>, int> runs;
  for (const json& r : recs)
    ++runs[{r.value("instance", ""), r.contains("instance_fingerprint") && r["instance_fingerprint"].is_string()
                                         ? r["instance_fingerprint"].get<std::string>()
                                         : std::string()}];
  sqlite3_stmt* s = db.prepare("INSERT INTO instances VALUES (?, ?, ?)");
  for (const auto& [key, n] : runs) {
    bind_value(s, 1, key.first);
    bind_value(s, 2, key.second.empty() ? json() : json(key.second));
    bind_value(s, 3, n);
    db.step(s);
  }
  return runs.size();
}

}  // namespace

ExportCounts export_sqlite(const std::string& results, const std::string& db_path) {
  const std::vector<json> recs = load_results(results);
  if (recs.empty()) throw InputError(results, "", "holds no records");
  const fs::path results_dir = report::results_dir_of(results);
  const std::string tmp = fmt::format("{}.tmp-{}", db_path, ::getpid());
  fs::remove(tmp);
  ExportCounts c;
  try {
    Db db(tmp);
    db.exec("BEGIN");
    create_tables(db);
    c.runs = insert_runs(db, recs);
    c.trace_points = insert_traces(db, recs, results_dir);
    c.instances = insert_instances(db, recs);
    db.exec("COMMIT");
  } catch (...) {
    fs::remove(tmp);
    throw;
  }
  fs::rename(tmp, db_path);
  return c;
}

}  // namespace vp
