#include "campaign/records.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <tuple>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/json.hpp"

namespace vp {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
// The record schema (docs/formats.md) as far as readers rely on it: field
// types, and the fields every record has. A record that breaks it is an
// InputError at its line, never a crash in the report or the merge.
void check_record(const json& j, const std::string& path, std::size_t line) {
  auto bad = [&](const std::string& field, const std::string& why) {
    throw InputError(path, fmt::format("line {}", line), fmt::format("field \"{}\": {}", field, why));
  };
  if (!j.is_object() || !j.contains("format") || j["format"] != "vpbench-record/1")
    throw InputError(path, fmt::format("line {}", line), "not a vpbench-record/1 object");
  for (const char* k : {"run_id", "instance", "solver", "label", "status", "rcc", "seed", "objective", "views",
                        "coverage", "lower_bound", "time_s", "time_to_best_s", "wall_s", "solution"})
    if (!j.contains(k)) bad(k, "missing");
  for (const char* k : {"run_id", "campaign", "campaign_hash", "instance", "instance_key", "solver", "label", "status",
                        "commit", "vpbench_version", "host", "machine", "message", "bound_proof"})
    if (j.contains(k) && !j[k].is_string()) bad(k, "expected a string");
  for (const char* k : {"instance_fingerprint", "started", "solution", "log"})
    if (j.contains(k) && !j[k].is_string() && !j[k].is_null()) bad(k, "expected a string or null");
  for (const char* k : {"objective", "coverage", "lower_bound", "certified_bound", "time_s", "time_to_best_s", "wall_s",
                        "memory_peak_mb", "time_limit"})
    if (j.contains(k) && !j[k].is_number() && !j[k].is_null()) bad(k, "expected a number or null");
  static const char* const statuses[] = {"OPTIMAL", "FEASIBLE", "TIME_LIMIT", "INTERRUPTED", "INFEASIBLE",
                                         "ERROR",   "CRASH",    "TIMEOUT",    "MEMORY",      "INVALID"};
  if (std::find(std::begin(statuses), std::end(statuses), j["status"].get<std::string>()) == std::end(statuses))
    bad("status", fmt::format("'{}' is not a record status", j["status"].get<std::string>()));
  if (!j["rcc"].is_number()) bad("rcc", "expected a number");
  if (!j["seed"].is_number_unsigned()) bad("seed", "expected a non-negative integer");
  if (j.contains("views") && !j["views"].is_number_unsigned() && !j["views"].is_null())
    bad("views", "expected a count or null");
  if (j.contains("improve") && !j["improve"].is_boolean()) bad("improve", "expected true or false");
  if (j.contains("params") && !j["params"].is_object()) bad("params", "expected an object");
  if (j.contains("best_during_training") && !j["best_during_training"].is_null()) {
    const json& b = j["best_during_training"];
    if (!b.is_object() || !b.contains("objective") || !b["objective"].is_number() || !b.contains("verified") ||
        !b["verified"].is_boolean())
      bad("best_during_training", "expected {objective, views, coverage, time_s, verified}");
    if (b.contains("time_s") && !b["time_s"].is_number()) bad("best_during_training", "time_s: expected a number");
  }
  if (j.contains("tour") && !j["tour"].is_null()) {
    const json& t = j["tour"];
    if (!t.is_object() || (t.contains("status") && !t["status"].is_string()))
      bad("tour", "expected an object with a status string");
  }
}
}  // namespace

RecordFile read_records(const std::string& path, bool repair) {
  if (!fs::exists(path)) return RecordFile{path, {}, 0};
  if (!fs::is_regular_file(path)) throw InputError(path, "", "is not a regular file");
  std::size_t good_end = 0;
  RecordFile rf = parse_records(read_file(path), path, &good_end);
  if (rf.dropped_partial && repair) fs::resize_file(path, good_end);
  return rf;
}

RecordFile parse_records(std::string_view text, const std::string& path, std::size_t* good_end_out) {
  RecordFile rf;
  rf.path = path;
  std::size_t pos = 0, line = 0, good_end = 0;
  while (pos < text.size()) {
    ++line;
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {  // torn last line
      rf.dropped_partial = 1;
      break;
    }
    std::string_view l(text.data() + pos, nl - pos);
    if (!l.empty()) {
      json j;
      try {
        j = json::parse(l);
      } catch (const std::exception& e) {
        throw InputError(path, fmt::format("line {}", line), std::string("not a JSON record: ") + e.what());
      }
      check_record(j, path, line);
      rf.records.push_back(std::move(j));
    }
    pos = nl + 1;
    good_end = pos;
  }
  if (good_end_out) *good_end_out = good_end;
  return rf;
}

RecordWriter::RecordWriter(const std::string& path) : path_(path) {
  f_ = std::fopen(path.c_str(), "ab");
  if (!f_) throw InputError(path, "", "cannot open the result file for appending");
}

RecordWriter::~RecordWriter() {
  if (f_) std::fclose(f_);
}

void RecordWriter::append(const json& record) {
  std::string line = record.dump() + "\n";
  if (std::fwrite(line.data(), 1, line.size(), f_) != line.size() || std::fflush(f_) != 0 || ::fsync(fileno(f_)) != 0)
    throw std::runtime_error("cannot write a record to " + path_);
}

std::vector<json> load_results(const std::string& dir_or_file) {
  std::vector<std::string> files;
  if (fs::is_directory(dir_or_file)) {
    fs::path d(dir_or_file);
    if (fs::exists(d / "results.jsonl")) files.push_back((d / "results.jsonl").string());
    if (fs::is_directory(d / "shards"))
      for (const auto& e : fs::directory_iterator(d / "shards"))
        if (e.path().extension() == ".jsonl") files.push_back(e.path().string());
    std::sort(files.begin() + (files.empty() || files[0].find("results.jsonl") == std::string::npos ? 0 : 1),
              files.end());
    if (files.empty()) throw InputError(dir_or_file, "", "holds no results.jsonl and no shards/*.jsonl");
  } else if (fs::exists(dir_or_file)) {
    files.push_back(dir_or_file);
  } else {
    throw InputError(dir_or_file, "", "does not exist");
  }
  std::map<std::string, json> by_id;
  std::vector<json> out;
  for (const auto& f : files)
    for (auto& r : read_records(f, false).records) {
      const std::string id = r["run_id"].get<std::string>();
      if (by_id.count(id)) continue;  // a shard repeated in results.jsonl after a merge
      by_id[id] = r;
      out.push_back(std::move(r));
    }
  return out;
}

std::vector<json> merge_records(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const auto& in : inputs) {
    if (fs::is_directory(in)) {
      // A folder contributes its shards (emitted jobs) when it has any, else
      // its results.jsonl: merging the shards into results.jsonl and merging
      // again then gives the same set, not duplicates.
      fs::path d(in);
      std::vector<std::string> shards;
      if (fs::is_directory(d / "shards"))
        for (const auto& e : fs::directory_iterator(d / "shards"))
          if (e.path().extension() == ".jsonl") shards.push_back(e.path().string());
      std::sort(shards.begin(), shards.end());
      if (shards.empty() && fs::exists(d / "results.jsonl")) shards.push_back((d / "results.jsonl").string());
      files.insert(files.end(), shards.begin(), shards.end());
    } else {
      if (!fs::exists(in)) throw InputError(in, "", "does not exist");
      files.push_back(in);
    }
  }
  if (files.empty()) throw InputError("", "", "nothing to merge: no results.jsonl or shards/*.jsonl in the inputs");
  std::map<std::string, std::string> seen;  // run id -> file
  std::string commit, campaign, commit_file, campaign_file;
  std::vector<json> out;
  for (const auto& f : files)
    for (auto& r : read_records(f, false).records) {
      const std::string id = r["run_id"].get<std::string>();
      if (auto it = seen.find(id); it != seen.end())
        throw InputError(f, "", fmt::format("run {} is also in {}: duplicated record", id, it->second));
      seen[id] = f;
      // One campaign, which may have grown between the shards (its name
      // is the same, its definition's hash not).
      std::string c = r.value("commit", ""), h = r.value("campaign", "");
      if (commit.empty())
        commit = c, commit_file = f;
      else if (c != commit)
        throw InputError(f, "", fmt::format("records of vpbench {} mixed with {} from {}", c, commit, commit_file));
      if (campaign_file.empty())
        campaign = h, campaign_file = f;
      else if (h != campaign)
        throw InputError(f, "",
                         fmt::format("records of campaign {} mixed with {} from {}", h, campaign, campaign_file));
      out.push_back(std::move(r));
    }
  sort_records(out);
  return out;
}

void sort_records(std::vector<json>& records) {
  auto key = [](const json& r) {
    return std::make_tuple(r.value("instance", ""), r.value("label", ""), r.value("rcc", 0.0), r.value("seed", 0),
                           r.value("run_id", ""));
  };
  std::sort(records.begin(), records.end(), [&](const json& a, const json& b) { return key(a) < key(b); });
}

void write_records(const std::vector<json>& records, const std::string& path) {
  write_file_atomic(path, [&](std::ostream& o) {
    for (const auto& r : records) o << r.dump() << '\n';
  });
}

json outcome_fields(const json& record) {
  json o = record;
  for (const char* k : {"time_s", "time_to_best_s", "wall_s", "memory_peak_mb", "host", "machine", "started", "log"})
    o.erase(k);
  if (o.contains("tour") && o["tour"].is_object()) o["tour"].erase("planning_s");
  // An answered run's message holds only its execution's warnings (a solver
  // child that stalled or died and was run again): they vary between
  // executions as the times do, while the answer does not.
  if (answered(o.value("status", ""))) o.erase("message");
  return o;
}

bool answered(const std::string& s) { return s == "OPTIMAL" || s == "FEASIBLE" || s == "TIME_LIMIT"; }

}  // namespace vp
