// Result records of campaign runs: one JSON object per line ("vpbench-record/1",
// docs/formats.md), appended durably (flush + fsync per record) so a campaign
// killed at any moment loses at most the run in flight.
#pragma once
#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace vp {

struct RecordFile {
  std::string path;
  std::vector<nlohmann::json> records;  // complete records, in file order
  std::size_t dropped_partial = 0;      // a torn last line (a kill mid-write), removed
};

// Reads a .jsonl file. A last line without its newline is a record torn by a
// kill: it is dropped and, with `repair`, cut off the file so appends stay
// line-aligned. Any other unparsable line is an InputError (file, line, reason).
RecordFile read_records(const std::string& path, bool repair);
// The same from text; *good_end (optional) receives the length of the complete lines.
RecordFile parse_records(std::string_view text, const std::string& path, std::size_t* good_end = nullptr);

// Appends one record as a line and makes it durable before returning.
class RecordWriter {
 public:
  explicit RecordWriter(const std::string& path);
  ~RecordWriter();
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;
  void append(const nlohmann::json& record);

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
};

// All records of a result folder (results.jsonl and shards/*.jsonl) or a file.
std::vector<nlohmann::json> load_results(const std::string& dir_or_file);

// Combines shards into one result set (a folder contributes shards/*.jsonl,
// or its results.jsonl when it has no shards): duplicated run ids, mixed vpbench
// versions (commit) or records of different campaigns (by name: a campaign
// that grew keeps its name) are InputErrors naming the files. Sorted by
// sort_records.
std::vector<nlohmann::json> merge_records(const std::vector<std::string>& inputs);
// The canonical order of a result set: instance, label, rcc, seed, run id.
void sort_records(std::vector<nlohmann::json>& records);
void write_records(const std::vector<nlohmann::json>& records, const std::string& path);

// Is the status an answer that holds (a verified cover: OPTIMAL, FEASIBLE,
// TIME_LIMIT)? The one definition, for the runner, reports and references.
bool answered(const std::string& status);

// The fields that describe the outcome of a run, without the ones that vary
// between executions (times, memory, host, an answered run's warnings): what
// "the same results" means.
nlohmann::json outcome_fields(const nlohmann::json& record);

}  // namespace vp
