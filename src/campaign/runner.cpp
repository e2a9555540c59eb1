#include "campaign/runner.hpp"

#include <fmt/format.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "campaign/jobs.hpp"
#include "campaign/outcome.hpp"
#include "campaign/records.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/json.hpp"
#include "core/lock.hpp"
#include "core/status_line.hpp"
#include "core/process.hpp"
#include "instance/formats.hpp"
#include "solvers/run_spec.hpp"
#include "tours/tour.hpp"

namespace vp {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted.store(true); }

std::string host_name() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

// "CPU model, N cores" from /proc/cpuinfo (Linux), else the core count.
std::string machine_text() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model;
  while (model.empty() && std::getline(in, line))
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos)
      model = line.substr(line.find(':') + 2);
  const unsigned cores = std::thread::hardware_concurrency();
  return fmt::format("{}{} cores", model.empty() ? "" : model + ", ", cores);
}

std::string clock_text(double s) {
  auto t = static_cast<long>(std::lround(std::max(0.0, s)));
  return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
}

std::string iso_now() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The command-line flags of the campaign's tour stage (validated when parsed).
std::vector<std::string> tour_flags(const json& t) {
  std::vector<std::string> f;
  for (const auto& [k, v] : t.items()) {
    if (k == "budget" || k == "metres_per_unit" || k == "speed" || k == "dwell") continue;  // evaluation settings
    std::string flag = "--" + k;
    std::replace(flag.begin(), flag.end(), '_', '-');
    if (v.is_boolean()) {
      if (v.get<bool>()) f.push_back(flag);
    } else {
      f.push_back(flag);
      f.push_back(v.is_string() ? v.get<std::string>() : v.dump());
    }
  }
  return f;
}

}  // namespace

// Extracted and unit-cost instances are cached in the binary format
// (docs/formats.md, "Binary instance"): smaller and faster to load for
// every run that reads them.
std::string instance_format(const CampaignInstance& ci) { return ci.cached() ? "vpb" : ci.format; }

std::string instance_path(const CampaignInstance& ci, const std::string& output_dir) {
  if (!ci.cached()) return fs::absolute(ci.file).string();
  std::string key = ci.key.substr(ci.key.find(':') + 1);
  return fs::absolute(fs::path(output_dir) / "cache" / (ci.name + "-" + key + ".vpb")).string();
}

namespace {

// Creates the result folder (its lock is taken next, before anything in it is read).
fs::path create_result_folder(const CompareOptions& opt) {
  const fs::path dir(opt.output_dir);
  std::error_code made;
  fs::create_directories(dir, made);
  if (made || !fs::is_directory(dir))
    throw InputError(opt.output_dir, "", "cannot create the result folder: " + made.message());
  check_output_path((dir / "campaign.json").string());
  return dir;
}

// What every run of a campaign shares but its run id does not hash (the id
// holds the instance, solver, parameters, rcc, seed, time and memory limits
// and the tour stage): a folder's records are comparable only if these agree.
json shared_settings(const Campaign& c) {
  return {{"iteration_limit", c.iteration_limit}, {"timeout_grace", c.timeout_grace}};
}

// The folder belongs to one campaign: results of another one are never mixed
// in. The same campaign may grow (seeds, solvers, rcc values or instances
// added: new run ids beside the recorded ones) as long as the settings its
// run ids do not hold are unchanged.
void claim_folder(const Campaign& c, const CompareOptions& opt, const fs::path& dir) {
  for (const char* sub : {"solutions", "logs", "cache", "tours"}) fs::create_directories(dir / sub);
  const fs::path meta_path = dir / "campaign.json";
  json meta = {{"format", "vpbench-campaign-folder/1"},
               {"campaign", c.name},
               {"campaign_hash", c.hash},
               {"campaign_file", fs::absolute(c.path).string()},
               {"created", iso_now()},
               {"commit", opt.commit},
               {"settings", shared_settings(c)},
               {"definitions", json::array({c.hash})}};
  if (fs::exists(meta_path)) {
    const json old = parse_json(read_file(meta_path.string()), meta_path.string());
    if (old.value("campaign_hash", "") == c.hash) return;
    const bool grows = old.value("campaign", "") == c.name && old.contains("settings");
    if (!grows)
      throw InputError(opt.output_dir, "",
                       fmt::format("holds results of campaign '{}' ({}), not of '{}' ({}); use another folder",
                                   old.value("campaign", "?"), old.value("campaign_hash", "?"), c.name, c.hash));
    const json now = shared_settings(c);
    for (const auto& [k, v] : now.items())
      if (old["settings"].value(k, json()) != v)
        throw InputError(c.path, k,
                         fmt::format("is {} here but {} for the runs recorded in {}; a campaign may grow in its "
                                     "folder, not change what its runs were; use another folder",
                                     v.dump(), old["settings"].value(k, json()).dump(), opt.output_dir));
    meta["created"] = old.value("created", iso_now());
    meta["definitions"] = old.value("definitions", json::array({old.value("campaign_hash", "")}));
    meta["definitions"].push_back(c.hash);
  }
  write_file_atomic(meta_path.string(), [&](std::ostream& o) { o << meta.dump(2) << '\n'; });
}

// The campaign's runs, or just the ones `--run` names (every one must exist).
std::vector<Run> selected_runs(const Campaign& c, const CompareOptions& opt) {
  std::vector<Run> runs = expand_runs(c);
  if (opt.only.empty()) return runs;
  std::set<std::string> want(opt.only.begin(), opt.only.end());
  std::vector<Run> sel;
  for (const auto& r : runs)
    if (want.erase(r.id)) sel.push_back(r);
  if (!want.empty()) throw InputError(c.path, "", fmt::format("run {} is not part of this campaign", *want.begin()));
  return sel;
}

// A whole campaign appends to results.jsonl; single-run jobs each to a shard.
std::string record_path(const fs::path& dir, const Run& r, bool sharded) {
  return sharded ? (dir / "shards" / (r.id + ".jsonl")).string() : (dir / "results.jsonl").string();
}

// A recorded run must be the campaign's run of that id under the same
// names: a renamed instance or solver label would otherwise mix two
// descriptions of one run in the folder.
void check_recorded(const Campaign& c, const std::map<std::string, const Run*>& by_id, const json& rec,
                    const std::string& file) {
  const auto it = by_id.find(rec["run_id"].get<std::string>());
  if (it == by_id.end()) return;  // a run of an earlier definition: kept, not run again
  const Run& r = *it->second;
  const std::string instance = c.instances[r.instance].name, label = c.solvers[r.solver].label;
  if (rec.value("instance", "") != instance || rec.value("label", "") != label)
    throw InputError(file, "run " + r.id,
                     fmt::format("is recorded as instance '{}', solver '{}'; the campaign now calls it '{}', '{}'",
                                 rec.value("instance", ""), rec.value("label", ""), instance, label));
}

// Run ids already recorded (a resumed campaign, or a re-run job): skipped.
std::set<std::string> recorded_ids(const Campaign& c, const std::vector<Run>& runs, const CompareOptions& opt,
                                   const fs::path& dir, bool sharded) {
  std::map<std::string, const Run*> by_id;
  for (const auto& r : runs) by_id[r.id] = &r;
  std::set<std::string> done;
  if (sharded) {
    fs::create_directories(dir / "shards");
    for (const auto& r : runs) {
      const std::string path = record_path(dir, r, true);
      for (const auto& rec : read_records(path, true).records) {
        check_recorded(c, by_id, rec, path);
        done.insert(rec["run_id"].get<std::string>());
      }
    }
    return done;
  }
  RecordFile rf = read_records(record_path(dir, Run{}, false), true);
  if (rf.dropped_partial && !opt.quiet)
    fmt::print(stderr, "compare: dropped a torn last record in {} (a run was killed while writing)\n", rf.path);
  for (const auto& r : rf.records) {
    // Resuming with another build would mix versions in one result set.
    if (r.value("commit", "") != opt.commit)
      throw InputError(rf.path, "",
                       fmt::format("holds records of vpbench {}, this is {}; resume with that build or "
                                   "use another folder",
                                   r.value("commit", "?"), opt.commit));
    check_recorded(c, by_id, r, rf.path);
    done.insert(r["run_id"].get<std::string>());
  }
  return done;
}

// The unit-cost copy of an instance file (a campaign entry with "unit_costs").
void write_unit_cost_copy(const CampaignInstance& ci, const std::string& path) {
  Instance inst = read_instance(ci.file, parse_instance_format(ci.format));
  std::fill(inst.view_cost.begin(), inst.view_cost.end(), 1.0);
  inst.name = ci.name;
  inst.meta.emplace_back("costs", "unit (every view cost set to 1 from " + ci.file + ")");
  inst.finalize(ci.file);  // new costs, new fingerprint
  write_vpb(inst, path);
}

void extract_to(const CampaignInstance& ci, const std::string& path, bool quiet) {
  BuildReport rep;
  Instance inst = build_instance(ci.spec, &rep);
  write_vpb(inst, path);
  if (!quiet)
    fmt::print(stderr, "compare:   {} faces, {} views kept of {}, {} nonzeros, {:.2f} s\n", rep.mesh_faces,
               inst.num_views(), rep.candidate_views, inst.nnz(), rep.extract.seconds);
}

// Extraction (and the unit-cost copy of a file) once per distinct instance
// the pending runs need, cached by content hash. Returns the instances that
// could not be built, with the reason: their runs become ERROR records.
std::map<std::size_t, std::string> prepare_instances(const Campaign& c, const std::vector<Run>& pending,
                                                     const CompareOptions& opt) {
  std::map<std::size_t, std::string> failed;
  std::set<std::size_t> needed;
  for (const auto& r : pending) needed.insert(r.instance);
  for (std::size_t i : needed) {
    const auto& ci = c.instances[i];
    const std::string path = instance_path(ci, opt.output_dir);
    if (!ci.cached() || fs::exists(path)) continue;
    if (!opt.quiet)
      fmt::print(stderr, "compare: {} -> {}\n", ci.extract ? "extracting " + ci.name : ci.file + " with every cost 1",
                 path);
    try {
      if (ci.extract)
        extract_to(ci, path, opt.quiet);
      else
        write_unit_cost_copy(ci, path);
    } catch (const InputError& e) {
      failed[i] = e.what();
      if (!opt.quiet)
        fmt::print(stderr, "compare: cannot {} {}: {}\n", ci.extract ? "extract" : "read",
                   ci.extract ? ci.name : ci.file, e.what());
    }
  }
  return failed;
}

// The spec of one run, from the campaign's solver entry and the run's point.
RunSpec run_spec(const Campaign& c, const Run& r) {
  const auto& cs = c.solvers[r.solver];
  return RunSpec{.solver = cs.solver,
                 .params = cs.params,
                 .rcc = r.rcc,
                 .time_limit = time_limit_of(c, r),
                 .iteration_limit = c.iteration_limit > 0 ? c.iteration_limit : -1,
                 .seed = r.seed,
                 .improve = cs.improve};
}

// The command line of one run: `vpbench solve`, exactly as a user types it.
std::vector<std::string> solve_argv(const Campaign& c, const Run& r, const CompareOptions& opt,
                                    const std::string& solution) {
  const auto& ci = c.instances[r.instance];
  std::vector<std::string> a{opt.self_exe, "solve", instance_path(ci, opt.output_dir), "--format", instance_format(ci)};
  for (auto& f : to_argv(run_spec(c, r))) a.push_back(std::move(f));
  a.insert(a.end(), {"-o", solution});
  if (opt.reproducible) a.push_back("--reproducible");
  return a;
}

struct Active {
  Run run;
  pid_t pid = -1;
  Clock::time_point start;
  double deadline_s = 0;
  double peak_mb = 0;
  Clock::time_point next_poll;
  std::string killed;  // "TIMEOUT" / "MEMORY" when this process ended it
  std::string solution, log;
};

// Runs the pending runs, opt.jobs at a time, each `vpbench solve` in its own
// process group under the campaign's time and memory limits, and writes one
// verified record per run as it ends.
class Scheduler {
 public:
  Scheduler(const Campaign& c, const CompareOptions& opt, const fs::path& dir, std::vector<Run> pending,
            std::map<std::size_t, std::string> failed, bool sharded)
      : c_(c),
        opt_(opt),
        dir_(dir),
        pending_(std::move(pending)),
        failed_(std::move(failed)),
        sharded_(sharded),
        ctx_{host_name(), opt.version, opt.commit, machine_text()} {
    for (const auto& r : pending_) remaining_[r.instance]++;
  }

  // Returns when every run has ended or on SIGINT / SIGTERM (in-flight runs
  // killed, not recorded). Counts into `sum`.
  void run(CompareSummary& sum);

 private:
  void start(const Run& r, CompareSummary& sum);
  bool reap(Active& a, CompareSummary& sum);  // true when the run ended (recorded)
  void enforce_limits(Active& a);
  json finish(const Active& a, int wstatus, const rusage& ru);
  json tour_stage(const Active& a);
  const Instance& instance(std::size_t i);
  void print_progress(const json& rec, const Active& a, const CompareSummary& sum);
  void show_running(const CompareSummary& sum);
  void kill_active();

  const Campaign& c_;
  const CompareOptions& opt_;
  const fs::path dir_;
  const std::vector<Run> pending_;
  const std::map<std::size_t, std::string> failed_;
  const bool sharded_;
  const RecordContext ctx_;
  // Instances are loaded here only to verify answers, and dropped once no
  // pending run needs them.
  std::map<std::size_t, std::unique_ptr<Instance>> loaded_;
  std::map<std::size_t, std::size_t> remaining_;
  std::map<std::string, std::unique_ptr<RecordWriter>> writers_;
  std::vector<Active> active_;
  std::size_t finished_ = 0;
  Clock::time_point t0_ = Clock::now();
  StatusLine status_{!opt_.quiet};  // on a terminal: the runs in progress
};

const Instance& Scheduler::instance(std::size_t i) {
  auto& inst = loaded_[i];
  const auto& ci = c_.instances[i];
  if (!inst)
    inst = std::make_unique<Instance>(
        read_instance(instance_path(ci, opt_.output_dir), parse_instance_format(instance_format(ci))));
  return *inst;
}

// The optional tour stage: `vpbench tour` in a child (same isolation), then
// the coverage-versus-distance evaluation here.
json Scheduler::tour_stage(const Active& a) {
  const auto& ci = c_.instances[a.run.instance];
  const std::string out = (dir_ / "tours" / (a.run.id + ".json")).string();
  fs::remove(out);
  Command cmd{{opt_.self_exe, "tour", instance_path(ci, opt_.output_dir), a.solution, "-o", out, "--seed",
               std::to_string(a.run.seed), "-q"},
              a.log,
              true,
              ""};
  for (auto& f : tour_flags(c_.tour)) cmd.args.push_back(f);
  if (opt_.reproducible) cmd.args.push_back("--reproducible");
  const CommandExit e = run_command(cmd, c_.tour.value("total_time", 600.0) + c_.timeout_grace);
  if (e.timed_out) return {{"status", "TIMEOUT"}, {"planning_s", e.seconds}};
  if (e.code() != 0 || !fs::exists(out))
    return {{"status", WIFSIGNALED(e.wstatus) ? "CRASH" : "ERROR"},
            {"message", last_line(a.log)},
            {"planning_s", e.seconds}};
  try {
    const json t = read_tour(out);
    EvalOptions eo;
    eo.budget = c_.tour.value("budget", -1.0);
    eo.metres_per_unit = c_.tour.value("metres_per_unit", 1.0);
    eo.speed = c_.tour.value("speed", 1.0);
    eo.dwell = c_.tour.value("dwell", 0.0);
    json s = evaluate_tour(instance(a.run.instance), t, eo, out).summary;
    s["status"] = "OK";
    s["file"] = fs::relative(out, dir_).string();
    s["planning_s"] = e.seconds;
    return s;
  } catch (const InputError& err) {
    return {{"status", "ERROR"}, {"message", err.what()}, {"planning_s", e.seconds}};
  }
}

json Scheduler::finish(const Active& a, int wstatus, const rusage& ru) {
  const RunExit e{wstatus, a.killed, seconds_since(a.start),
                  std::max(a.peak_mb, static_cast<double>(ru.ru_maxrss) / 1024.0)};
  json rec = new_record(c_, a.run, ctx_, e, fs::relative(a.log, dir_).string());
  if (classify_exit(rec, c_, e, a.log, a.solution)) {
    try {
      add_verified_answer(rec, instance(a.run.instance), read_solution(a.solution),
                          fs::relative(a.solution, dir_).string());
    } catch (const InputError& err) {
      rec["status"] = "INVALID";
      rec["message"] = err.what();
    }
  }
  if (!c_.tour.is_null() && answered(rec["status"])) rec["tour"] = tour_stage(a);
  rec["started"] = iso_now();
  if (opt_.reproducible) scrub_execution_fields(rec);
  const std::string path = record_path(dir_, a.run, sharded_);
  auto& w = writers_[path];
  if (!w) w = std::make_unique<RecordWriter>(path);
  w->append(rec);
  if (--remaining_[a.run.instance] == 0) loaded_.erase(a.run.instance);
  return rec;
}

void Scheduler::start(const Run& r, CompareSummary& sum) {
  Active a;
  a.run = r;
  a.solution = (dir_ / "solutions" / (r.id + ".json")).string();
  a.log = (dir_ / "logs" / (r.id + ".log")).string();
  if (auto f = failed_.find(r.instance); f != failed_.end()) {
    // The instance could not be built: every run on it is an ERROR record.
    std::ofstream(a.log) << f->second << '\n';
    a.start = Clock::now();
    finish(a, 2 << 8, rusage{});
    ++finished_;
    ++sum.failed;
    return;
  }
  fs::remove(a.solution);  // a stale answer of a killed attempt must not be taken for this run's
  a.pid = spawn_command(Command{solve_argv(c_, r, opt_, a.solution), a.log, false, ""});
  a.start = Clock::now();
  a.next_poll = a.start;
  a.deadline_s = kill_after_s(c_, r);
  active_.push_back(std::move(a));
}

// The oldest run in progress, its time against its limit, and how many more.
void Scheduler::show_running(const CompareSummary& sum) {
  if (active_.empty() || !status_.active()) return;
  const Active& a = active_.front();
  status_.update(fmt::format("compare: [{}/{}] running {} {} rcc={} seed={}: {} of {}{}", finished_ + sum.skipped,
                             sum.total, c_.instances[a.run.instance].name, c_.solvers[a.run.solver].label, a.run.rcc,
                             a.run.seed, clock_text(seconds_since(a.start)), clock_text(time_limit_of(c_, a.run)),
                             active_.size() > 1 ? fmt::format(" (+{} more)", active_.size() - 1) : ""));
}

void Scheduler::print_progress(const json& rec, const Active& a, const CompareSummary& sum) {
  status_.clear();
  const double el = seconds_since(t0_);
  const double eta = el / static_cast<double>(finished_) * static_cast<double>(pending_.size() - finished_);
  const std::string what = rec["objective"].is_null() ? rec["message"].get<std::string>()
                                                      : fmt::format("{} views", rec["views"].get<std::size_t>());
  fmt::print(stderr, "compare: [{}/{}] {} failed, elapsed {}, remaining ~{} | {} {} rcc={} seed={}: {} {}\n",
             finished_ + sum.skipped, sum.total, sum.failed, clock_text(el), clock_text(eta),
             c_.instances[a.run.instance].name, c_.solvers[a.run.solver].label, a.run.rcc, a.run.seed,
             rec["status"].get<std::string>(), what);
}

bool Scheduler::reap(Active& a, CompareSummary& sum) {
  int wstatus = 0;
  rusage ru{};
  if (::wait4(a.pid, &wstatus, WNOHANG, &ru) != a.pid) return false;
  ::kill(-a.pid, SIGKILL);  // grandchildren (CBC, Ipopt) go with it
  const json rec = finish(a, wstatus, ru);
  ++finished_;
  if (!answered(rec["status"])) ++sum.failed;
  if (!opt_.quiet) print_progress(rec, a, sum);
  return true;
}

void Scheduler::enforce_limits(Active& a) {
  const auto now = Clock::now();
  if (c_.memory_limit_mb && now >= a.next_poll) {
    a.peak_mb = std::max(a.peak_mb, group_rss_mb(a.pid));
    a.next_poll = now + std::chrono::milliseconds(50);
    if (a.peak_mb > *c_.memory_limit_mb && a.killed.empty()) {
      a.killed = "MEMORY";
      ::kill(-a.pid, SIGKILL);
    }
  }
  if (seconds_since(a.start) > a.deadline_s && a.killed.empty()) {
    a.killed = "TIMEOUT";
    ::kill(-a.pid, SIGKILL);
  }
}

void Scheduler::kill_active() {
  for (auto& a : active_) {
    ::kill(-a.pid, SIGKILL);
    ::waitpid(a.pid, nullptr, 0);
  }
}

void Scheduler::run(CompareSummary& sum) {
  auto previous_int = std::signal(SIGINT, on_interrupt);
  auto previous_term = std::signal(SIGTERM, on_interrupt);
  const auto jobs = static_cast<std::size_t>(std::max(1, opt_.jobs));
  std::size_t next = 0;
  while ((next < pending_.size() || !active_.empty()) && !g_interrupted.load()) {
    while (next < pending_.size() && active_.size() < jobs) start(pending_[next++], sum);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    for (std::size_t k = 0; k < active_.size();) {
      if (reap(active_[k], sum)) {
        active_.erase(active_.begin() + static_cast<std::ptrdiff_t>(k));
        continue;
      }
      enforce_limits(active_[k++]);
    }
    show_running(sum);
  }
  status_.clear();
  sum.interrupted = g_interrupted.load();
  if (sum.interrupted) kill_active();
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  sum.done = finished_;
  writers_.clear();
}

}  // namespace

CompareSummary run_campaign(const Campaign& c, const CompareOptions& opt) {
  const fs::path dir = create_result_folder(opt);
  // A whole campaign owns the folder; single-run jobs share it.
  const bool sharded = !opt.only.empty();
  const FolderLock lock(dir.string(), sharded ? FolderLock::Mode::Shared : FolderLock::Mode::Exclusive);
  claim_folder(c, opt, dir);

  const std::vector<Run> runs = selected_runs(c, opt);
  CompareSummary sum;
  sum.total = runs.size();
  std::set<std::string> done = recorded_ids(c, runs, opt, dir, sharded);
  const bool emitting = !opt.emit_jobs.empty() || !opt.emit_slurm.empty();
  // Emitted jobs record into shards: a campaign emitted again leaves out
  // the runs whose jobs already ran.
  if (emitting && !sharded) done.merge(recorded_ids(c, runs, opt, dir, true));
  std::vector<Run> pending;
  for (const auto& r : runs)
    if (!done.count(r.id)) pending.push_back(r);
  sum.skipped = runs.size() - pending.size();
  if (!opt.quiet) {
    for (const auto& s : c.skipped) fmt::print(stderr, "compare: {}\n", s);
    fmt::print(stderr, "compare: campaign '{}': {} runs, {} already recorded, {} to do\n", c.name, runs.size(),
               sum.skipped, pending.size());
  }
  auto failed = prepare_instances(c, pending, opt);
  if (emitting) {
    emit_jobs(c, opt, pending);
    return sum;
  }

  Scheduler(c, opt, dir, std::move(pending), std::move(failed), sharded).run(sum);
  if (sum.interrupted) {
    fmt::print(stderr, "compare: interrupted: {} run(s) recorded; the same command resumes the rest\n", sum.done);
    return sum;
  }
  if (!sharded) {
    // Complete: the records in their canonical order (they were appended in
    // completion order, which depends on -j), replaced atomically.
    const std::string path = (dir / "results.jsonl").string();
    std::vector<json> all = read_records(path, false).records;
    sort_records(all);
    write_records(all, path);
  }
  if (!opt.quiet)
    fmt::print(stderr, "compare: {} runs done, {} failed, {} skipped (already recorded); results in {}\n", sum.done,
               sum.failed, sum.skipped, sharded ? (dir / "shards").string() : (dir / "results.jsonl").string());
  return sum;
}

}  // namespace vp
