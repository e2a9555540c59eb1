#include "campaign/runner.hpp"

#include "core/lock.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "campaign/records.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/json.hpp"
#include "instance/formats.hpp"
#include "solution/verify.hpp"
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

std::string clock_text(double s) {
  auto t = static_cast<long>(std::lround(std::max(0.0, s)));
  return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string iso_now() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// Resident memory of every process in the group (the solve process and the
// CBC / Ipopt children it forks), from /proc/<pid>/stat: pgrp is field 5 and
// rss (pages) field 24.
// A process can end between readdir listing it and the read of its stat
// file, which then fails with ESRCH. std::ifstream turns that into an
// exception (basic_filebuf::underflow), which ended a whole campaign as an
// internal error; so the file is read with read(2), and a process that is
// gone reads as empty.
std::string read_proc_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return {};
  std::string s;
  char buf[512];
  for (ssize_t got; (got = ::read(fd, buf, sizeof buf)) > 0;) s.append(buf, static_cast<std::size_t>(got));
  ::close(fd);
  return s;
}

double group_rss_mb(pid_t pgid) {
  static const double page_mb = static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
  double total = 0;
  const std::unique_ptr<DIR, int (*)(DIR*)> d(::opendir("/proc"), ::closedir);
  if (!d) return 0;
  while (dirent* e = ::readdir(d.get())) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    const std::string s = read_proc_file(std::string("/proc/") + e->d_name + "/stat");
    auto close = s.rfind(')');
    if (close == std::string::npos) continue;
    std::vector<std::string> f;
    std::size_t p = close + 2;
    while (p < s.size() && f.size() < 23) {
      auto q = s.find(' ', p);
      f.push_back(s.substr(p, q - p));
      if (q == std::string::npos) break;
      p = q + 1;
    }
    // After "pid (comm)": f[0] = state (field 3), f[2] = pgrp (field 5), f[21] = rss (field 24).
    if (f.size() >= 22 && std::atol(f[2].c_str()) == pgid) total += std::atof(f[21].c_str()) * page_mb;
  }
  return total;
}

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// Starts `args` (args[0] = the binary) in its own process group with stdout
// and stderr to `log`; the child dies with this process.
pid_t spawn(std::vector<std::string> args, const std::string& log, bool append) {
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC) | O_CLOEXEC, 0644);
  if (log_fd < 0) throw InputError(log, "", "cannot create the run's log file");
  pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed campaign leaves no orphan runs
    if (::getppid() != parent) ::_exit(127);
    int nul = ::open("/dev/null", O_RDONLY);
    ::dup2(nul, 0);
    ::dup2(log_fd, 1);
    ::dup2(log_fd, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(log_fd);
  ::setpgid(pid, pid);
  return pid;
}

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

}  // namespace

std::string instance_format(const CampaignInstance& ci) { return ci.cached() ? "vpi" : ci.format; }

std::string instance_path(const CampaignInstance& ci, const std::string& output_dir) {
  if (!ci.cached()) return fs::absolute(ci.file).string();
  std::string key = ci.key.substr(ci.key.find(':') + 1);
  return fs::absolute(fs::path(output_dir) / "cache" / (ci.name + "-" + key + ".vpi")).string();
}

CompareSummary run_campaign(const Campaign& c, const CompareOptions& opt) {
  const fs::path dir(opt.output_dir);
  std::error_code made;
  fs::create_directories(dir, made);
  if (made || !fs::is_directory(dir)) throw InputError(opt.output_dir, "", "cannot create the result folder: " + made.message());
  check_output_path((dir / "campaign.json").string());
  // A whole campaign owns the folder; single-run jobs share it.
  const FolderLock lock(dir.string(), opt.only.empty() ? FolderLock::Mode::Exclusive : FolderLock::Mode::Shared);
  fs::create_directories(dir / "solutions");
  fs::create_directories(dir / "logs");
  fs::create_directories(dir / "cache");
  // The folder belongs to one campaign: results of another one are never mixed in.
  const fs::path meta_path = dir / "campaign.json";
  if (fs::exists(meta_path)) {
    json meta = parse_json(read_file(meta_path.string()), meta_path.string());
    if (meta.value("campaign_hash", "") != c.hash)
      throw InputError(opt.output_dir, "",
                       fmt::format("holds results of campaign '{}' ({}), not of '{}' ({}); use another folder",
                                   meta.value("campaign", "?"), meta.value("campaign_hash", "?"), c.name, c.hash));
  } else {
    json meta = {{"format", "vpbench-campaign-folder/1"}, {"campaign", c.name}, {"campaign_hash", c.hash},
                 {"campaign_file", fs::absolute(c.path).string()}, {"created", iso_now()}, {"commit", opt.commit}};
    write_file_atomic(meta_path.string(), [&](std::ostream& o) { o << meta.dump(2) << '\n'; });
  }

  std::vector<Run> runs = expand_runs(c);
  CompareSummary sum;
  if (!opt.only.empty()) {
    std::set<std::string> want(opt.only.begin(), opt.only.end());
    std::vector<Run> sel;
    for (const auto& r : runs)
      if (want.erase(r.id)) sel.push_back(r);
    if (!want.empty())
      throw InputError(c.path, "", fmt::format("run {} is not part of this campaign", *want.begin()));
    runs = std::move(sel);
  }
  sum.total = runs.size();

  // Records already written (a resumed campaign, or a re-run job) are skipped.
  std::set<std::string> done;
  const bool sharded = !opt.only.empty();
  auto record_path = [&](const Run& r) {
    return sharded ? (dir / "shards" / (r.id + ".jsonl")).string() : (dir / "results.jsonl").string();
  };
  if (sharded) fs::create_directories(dir / "shards");
  if (!sharded) {
    RecordFile rf = read_records(record_path(Run{}), true);
    if (rf.dropped_partial && !opt.quiet)
      fmt::print(stderr, "compare: dropped a torn last record in {} (a run was killed while writing)\n", rf.path);
    for (const auto& r : rf.records) {
      // Resuming with another build would mix versions in one result set.
      if (r.value("commit", "") != opt.commit)
        throw InputError(rf.path, "", fmt::format("holds records of vpbench {}, this is {}; resume with that build or "
                                                  "use another folder", r.value("commit", "?"), opt.commit));
      done.insert(r["run_id"].get<std::string>());
    }
  } else {
    for (const auto& r : runs)
      for (const auto& rec : read_records(record_path(r), true).records) done.insert(rec["run_id"].get<std::string>());
  }
  std::vector<Run> pending;
  for (const auto& r : runs)
    if (!done.count(r.id)) pending.push_back(r);
  sum.skipped = runs.size() - pending.size();
  if (!opt.quiet) {
    for (const auto& s : c.skipped) fmt::print(stderr, "compare: {}\n", s);
    fmt::print(stderr, "compare: campaign '{}': {} runs, {} already recorded, {} to do\n", c.name, runs.size(),
               sum.skipped, pending.size());
  }

  // Extraction (and the unit-cost copy of a file) once per distinct
  // instance, cached by content hash.
  std::map<std::size_t, std::string> failed_instances;  // index -> reason
  {
    std::set<std::size_t> needed;
    for (const auto& r : pending) needed.insert(r.instance);
    for (std::size_t i : needed) {
      const auto& ci = c.instances[i];
      if (!ci.cached()) continue;
      std::string path = instance_path(ci, opt.output_dir);
      if (fs::exists(path)) continue;
      if (!ci.extract) {
        if (!opt.quiet) fmt::print(stderr, "compare: {} with every cost 1 -> {}\n", ci.file, path);
        try {
          Instance inst = read_instance(ci.file, parse_instance_format(ci.format));
          std::fill(inst.view_cost.begin(), inst.view_cost.end(), 1.0);
          inst.name = ci.name;
          inst.meta.emplace_back("costs", "unit (every view cost set to 1 from " + ci.file + ")");
          write_vpi(inst, path);
        } catch (const InputError& e) {
          failed_instances[i] = e.what();
          if (!opt.quiet) fmt::print(stderr, "compare: cannot read {}: {}\n", ci.file, e.what());
        }
        continue;
      }
      if (!opt.quiet) fmt::print(stderr, "compare: extracting {} -> {}\n", ci.name, path);
      try {
        BuildReport rep;
        Instance inst = build_instance(ci.spec, &rep);
        write_vpi(inst, path);
        if (!opt.quiet)
          fmt::print(stderr, "compare:   {} faces, {} views kept of {}, {} nonzeros, {:.2f} s\n", rep.mesh_faces,
                     inst.num_views(), rep.candidate_views, inst.nnz(), rep.extract.seconds);
      } catch (const InputError& e) {
        failed_instances[i] = e.what();
        if (!opt.quiet) fmt::print(stderr, "compare: cannot extract {}: {}\n", ci.name, e.what());
      }
    }
  }

  auto solve_args = [&](const Run& r, const std::string& solution) {
    const auto& ci = c.instances[r.instance];
    const auto& cs = c.solvers[r.solver];
    std::vector<std::string> a{opt.self_exe, "solve", instance_path(ci, opt.output_dir), "--format",
                               instance_format(ci), "--solver", cs.solver};
    for (const auto& p : cs.params) a.insert(a.end(), {"--param", p});
    a.insert(a.end(), {"--rcc", fmt::format("{}", r.rcc), "--time-limit", fmt::format("{}", c.time_limit), "--seed",
                       std::to_string(r.seed), "-o", solution});
    if (cs.improve) a.push_back("--improve");
    if (c.iteration_limit > 0) a.insert(a.end(), {"--iteration-limit", std::to_string(c.iteration_limit)});
    if (opt.reproducible) a.push_back("--reproducible");
    return a;
  };

  if (!opt.emit_jobs.empty() || !opt.emit_slurm.empty()) {
    const std::string self = fs::absolute(opt.self_exe).string();
    const std::string camp = fs::absolute(c.path).string();
    const std::string out = fs::absolute(opt.output_dir).string();
    // Every substitution below is quoted; a line break would still end a
    // comment or an #SBATCH line, so paths holding control characters are refused.
    for (const std::string* p : {&self, &camp, &out, &opt.emit_slurm, &opt.emit_jobs})
      if (std::any_of(p->begin(), p->end(), [](unsigned char ch) { return ch < 0x20 || ch == 0x7f; }))
        throw InputError(*p, "", "a path with control characters cannot be written into a job script");
    if (!opt.emit_jobs.empty())
      write_file_atomic(opt.emit_jobs, [&](std::ostream& o) {
        for (const auto& r : pending)
          o << quote(self) << " compare " << quote(camp) << " -o " << quote(out) << " --run " << r.id
            << (opt.reproducible ? " --reproducible" : "") << " -q\n";
      });
    if (!opt.emit_slurm.empty()) {
      double minutes = std::ceil((c.time_limit * 1.1 + c.timeout_grace + 120) / 60.0);
      write_file_atomic(opt.emit_slurm, [&](std::ostream& o) {
        o << "#!/bin/bash\n# vpbench campaign " << quote(c.name) << ": " << pending.size()
          << " runs as a Slurm job array. Submit with: sbatch " << quote(opt.emit_slurm) << "\n"
          << "# then: vpbench merge " << quote(out) << " -o " << quote(out + "/results.jsonl") << "\n"
          << "#SBATCH --job-name=vpbench-" << c.name << "\n#SBATCH --array=0-"
          << (pending.empty() ? 0 : pending.size() - 1) << "\n#SBATCH --cpus-per-task=1\n#SBATCH --time="
          << static_cast<long>(minutes) << "\n#SBATCH --mem=" << static_cast<long>(c.memory_limit_mb.value_or(4096) + 512)
          << "M\n#SBATCH --output=" << quote(out + "/logs/slurm-%A_%a.out") << "\nset -euo pipefail\nRUNS=(";
        for (const auto& r : pending) o << "\n  " << r.id;
        o << "\n)\nexec " << quote(self) << " compare " << quote(camp) << " -o " << quote(out)
          << " --run \"${RUNS[$SLURM_ARRAY_TASK_ID]}\"" << (opt.reproducible ? " --reproducible" : "") << " -q\n";
      });
      fs::permissions(opt.emit_slurm, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
    }
    if (!opt.quiet)
      fmt::print(stderr, "compare: wrote {} job(s){}{}; afterwards: vpbench merge {} -o {}/results.jsonl\n",
                 pending.size(), opt.emit_jobs.empty() ? "" : " to " + opt.emit_jobs,
                 opt.emit_slurm.empty() ? "" : " and the Slurm array " + opt.emit_slurm, out, out);
    return sum;
  }

  // Instances are loaded here only to verify answers, and dropped once no
  // pending run needs them.
  std::map<std::size_t, std::unique_ptr<Instance>> loaded;
  std::map<std::size_t, std::size_t> remaining_per_instance;
  for (const auto& r : pending) remaining_per_instance[r.instance]++;
  std::map<std::string, std::unique_ptr<RecordWriter>> writers;
  const std::string host = host_name();

  // The optional tour stage: `vpbench tour` in a child (same isolation), then
  // the coverage-versus-distance evaluation here.
  fs::create_directories(dir / "tours");
  auto tour_stage = [&](const Active& a) -> json {
    const auto& ci = c.instances[a.run.instance];
    std::string out = (dir / "tours" / (a.run.id + ".json")).string();
    fs::remove(out);
    std::vector<std::string> args{opt.self_exe, "tour", instance_path(ci, opt.output_dir), a.solution, "-o", out,
                                  "--seed", std::to_string(a.run.seed), "-q"};
    for (auto& f : tour_flags(c.tour)) args.push_back(f);
    if (opt.reproducible) args.push_back("--reproducible");
    const double limit = c.tour.value("total_time", 600.0) + c.timeout_grace;
    pid_t pid = spawn(args, a.log, true);
    const auto t0 = Clock::now();
    int st = 0;
    bool killed = false;
    while (::waitpid(pid, &st, WNOHANG) == 0) {
      if (std::chrono::duration<double>(Clock::now() - t0).count() > limit && !killed) {
        ::kill(-pid, SIGKILL);
        killed = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(-pid, SIGKILL);
    double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    if (killed) return {{"status", "TIMEOUT"}, {"planning_s", secs}};
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0 || !fs::exists(out))
      return {{"status", WIFSIGNALED(st) ? "CRASH" : "ERROR"}, {"message", last_line(a.log)}, {"planning_s", secs}};
    try {
      json t = read_tour(out);
      auto& inst = loaded[a.run.instance];
      EvalOptions eo;
      eo.budget = c.tour.value("budget", -1.0);
      eo.metres_per_unit = c.tour.value("metres_per_unit", 1.0);
      eo.speed = c.tour.value("speed", 1.0);
      eo.dwell = c.tour.value("dwell", 0.0);
      json s = evaluate_tour(*inst, t, eo).summary;
      s["status"] = "OK";
      s["file"] = fs::relative(out, dir).string();
      s["planning_s"] = secs;
      return s;
    } catch (const InputError& e) {
      return {{"status", "ERROR"}, {"message", e.what()}, {"planning_s", secs}};
    }
  };

  auto finish = [&](const Active& a, int wstatus, const rusage& ru) {
    const auto& ci = c.instances[a.run.instance];
    const auto& cs = c.solvers[a.run.solver];
    double wall = std::chrono::duration<double>(Clock::now() - a.start).count();
    json rec = {{"format", "vpbench-record/1"},
                {"campaign", c.name},
                {"campaign_hash", c.hash},
                {"run_id", a.run.id},
                {"instance", ci.name},
                {"instance_key", ci.key},
                {"instance_fingerprint", nullptr},
                {"solver", cs.solver},
                {"label", cs.label},
                {"params", json::object()},
                {"improve", cs.improve},
                {"rcc", a.run.rcc},
                {"seed", a.run.seed},
                {"time_limit", c.time_limit},
                {"status", "ERROR"},
                {"objective", nullptr},
                {"views", nullptr},
                {"coverage", nullptr},
                {"lower_bound", nullptr},
                {"time_s", nullptr},
                {"time_to_best_s", nullptr},
                {"wall_s", wall},
                {"memory_peak_mb", std::max(a.peak_mb, static_cast<double>(ru.ru_maxrss) / 1024.0)},
                {"host", host},
                {"vpbench_version", opt.version},
                {"commit", opt.commit},
                {"started", nullptr},
                {"solution", nullptr},
                {"log", fs::relative(a.log, dir).string()},
                {"message", ""}};
    for (const auto& p : cs.params) {
      auto eq = p.find('=');
      rec["params"][p.substr(0, eq)] = p.substr(eq + 1);
    }
    const double peak_mb = rec["memory_peak_mb"].get<double>();
    if (!a.killed.empty()) {
      rec["status"] = a.killed;
      rec["message"] = a.killed == "TIMEOUT"
                           ? fmt::format("killed after {:.1f} s (limit {} s + grace)", wall, c.time_limit)
                           : fmt::format("killed at {:.0f} MB resident (limit {} MB)", a.peak_mb, *c.memory_limit_mb);
    } else if (c.memory_limit_mb && peak_mb > *c.memory_limit_mb) {
      // Over the limit, but finished between two polls: the peak wait4
      // reports decides, so the outcome does not depend on polling luck.
      rec["status"] = "MEMORY";
      rec["message"] = fmt::format("peak {:.0f} MB resident (limit {} MB)", peak_mb, *c.memory_limit_mb);
    } else if (WIFSIGNALED(wstatus)) {
      rec["status"] = "CRASH";
      rec["message"] = fmt::format("terminated by signal {} ({})", WTERMSIG(wstatus), ::strsignal(WTERMSIG(wstatus)));
    } else if (int code = WEXITSTATUS(wstatus); code != 0 && code != 1) {
      std::string last = last_line(a.log);
      rec["status"] = last.find("out of memory") != std::string::npos ? "MEMORY" : "ERROR";
      rec["message"] = fmt::format("exit status {}: {}", code, last);
    } else if (!fs::exists(a.solution)) {
      // A sanitizer build reports a crash and exits with status 1.
      std::string log = last_line(a.log);
      bool sanitizer = false;
      {
        std::ifstream in(a.log);
        for (std::string l; std::getline(in, l);)
          if (l.find("ERROR: AddressSanitizer") != std::string::npos || l.find("runtime error:") != std::string::npos) {
            sanitizer = true;
            log = l;
            break;
          }
      }
      rec["status"] = sanitizer ? "CRASH" : "ERROR";
      rec["message"] = sanitizer ? log : fmt::format("exit status {} but no solution file", code);
    } else {
      try {
        Solution sol = read_solution(a.solution);
        auto& inst = loaded[a.run.instance];
        if (!inst) inst = std::make_unique<Instance>(read_instance(instance_path(ci, opt.output_dir),
                                                                   parse_instance_format(instance_format(ci))));
        Verdict v = verify(*inst, sol);
        rec["instance_fingerprint"] = inst->fingerprint();
        rec["solution"] = fs::relative(a.solution, dir).string();
        rec["lower_bound"] = sol.lower_bound ? json(*sol.lower_bound) : json(nullptr);
        rec["certified_bound"] = v.certified_bound ? json(*v.certified_bound) : json(nullptr);
        rec["bound_proof"] = sol.bound_proof;
        rec["time_s"] = sol.time_s;
        rec["params"] = sol.params;
        // The verifier's own figures, not the solver's.
        rec["objective"] = v.objective;
        rec["views"] = sol.selected.size();
        rec["coverage"] = v.coverage;
        double ttb = sol.time_s;
        for (const auto& tp : sol.trace)
          if (std::isfinite(tp.objective) && tp.objective <= v.objective + 1e-9) {
            ttb = tp.time_s;
            break;
          }
        rec["time_to_best_s"] = ttb;
        // The RL agents' anytime answer (Kaba: "at least as good as greedy"),
        // verified here like the plan.
        if (sol.extra.contains("best_during_training") && sol.extra["best_during_training"].is_object()) {
          Solution bt = sol;
          bt.selected.clear();
          bt.objective = sol.extra["best_during_training"].value("objective", 0.0);   // the claims the verifier checks
          bt.coverage = sol.extra["best_during_training"].value("coverage", 0.0);
          for (const auto& v : sol.extra["best_during_training"].value("selected", nlohmann::json::array()))
            if (v.is_number_integer()) bt.selected.push_back(ViewId(v.get<std::int32_t>()));
          Verdict bv = verify(*inst, bt);
          rec["best_during_training"] = {{"objective", bv.objective}, {"views", bt.selected.size()},
                                         {"coverage", bv.coverage}, {"verified", bv.ok}};
        }
        std::string st = to_string(sol.status);
        std::transform(st.begin(), st.end(), st.begin(), [](unsigned char ch) { return std::toupper(ch); });
        rec["status"] = st;
        if (sol.status != SolveStatus::Infeasible && sol.status != SolveStatus::Error && !v.ok) {
          rec["status"] = "INVALID";
          std::string why;
          for (const auto& p : v.problems) why += (why.empty() ? "" : "; ") + p;
          rec["message"] = why;
        } else if (sol.status == SolveStatus::Error) {
          rec["message"] = sol.extra.value("error", "");
        }
      } catch (const InputError& e) {
        rec["status"] = "INVALID";
        rec["message"] = e.what();
      }
    }
    if (!c.tour.is_null() && (rec["status"] == "OPTIMAL" || rec["status"] == "FEASIBLE" || rec["status"] == "TIME_LIMIT"))
      rec["tour"] = tour_stage(a);
    rec["started"] = iso_now();
    if (opt.reproducible) {
      // What measures the execution, not the outcome (outcome_fields keeps the rest).
      for (const char* k : {"time_s", "time_to_best_s", "wall_s", "memory_peak_mb"})
        if (!rec[k].is_null()) rec[k] = 0;
      rec["host"] = "";
      rec["started"] = "";
      if (rec.contains("tour") && rec["tour"].contains("planning_s")) rec["tour"]["planning_s"] = 0;
    }
    auto& w = writers[record_path(a.run)];
    if (!w) w = std::make_unique<RecordWriter>(record_path(a.run));
    w->append(rec);
    if (--remaining_per_instance[a.run.instance] == 0) loaded.erase(a.run.instance);
    return rec;
  };

  auto previous_int = std::signal(SIGINT, on_interrupt);
  auto previous_term = std::signal(SIGTERM, on_interrupt);
  const auto t0 = Clock::now();
  std::vector<Active> active;
  std::size_t next = 0, finished = 0;
  const int jobs = std::max(1, opt.jobs);
  while ((next < pending.size() || !active.empty()) && !g_interrupted.load()) {
    while (next < pending.size() && static_cast<int>(active.size()) < jobs) {
      const Run& r = pending[next++];
      Active a;
      a.run = r;
      a.solution = (dir / "solutions" / (r.id + ".json")).string();
      a.log = (dir / "logs" / (r.id + ".log")).string();
      if (failed_instances.count(r.instance)) {
        // The instance could not be built: every run on it is an ERROR record.
        std::ofstream(a.log) << failed_instances[r.instance] << '\n';
        a.start = Clock::now();
        rusage ru{};
        json rec = finish(a, 2 << 8, ru);
        ++finished;
        ++sum.failed;
        continue;
      }
      fs::remove(a.solution);  // a stale answer of a killed attempt must not be taken for this run's
      std::vector<std::string> args = solve_args(r, a.solution);
      a.pid = spawn(args, a.log, false);
      a.start = Clock::now();
      a.next_poll = a.start;
      a.deadline_s = c.time_limit * 1.1 + c.timeout_grace;
      active.push_back(std::move(a));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    for (std::size_t k = 0; k < active.size();) {
      Active& a = active[k];
      int wstatus = 0;
      rusage ru{};
      pid_t got = ::wait4(a.pid, &wstatus, WNOHANG, &ru);
      if (got == a.pid) {
        ::kill(-a.pid, SIGKILL);  // grandchildren (CBC, Ipopt) go with it
        json rec = finish(a, wstatus, ru);
        ++finished;
        const std::string st = rec["status"];
        bool ok = st == "OPTIMAL" || st == "FEASIBLE" || st == "TIME_LIMIT";
        if (!ok) ++sum.failed;
        if (!opt.quiet) {
          double el = std::chrono::duration<double>(Clock::now() - t0).count();
          double eta = el / static_cast<double>(finished) * static_cast<double>(pending.size() - finished);
          std::string what = rec["objective"].is_null() ? rec["message"].get<std::string>()
                                                        : fmt::format("{} views", rec["views"].get<std::size_t>());
          fmt::print(stderr, "compare: [{}/{}] {} failed, elapsed {}, remaining ~{} | {} {} rcc={} seed={}: {} {}\n",
                     finished + sum.skipped, sum.total, sum.failed, clock_text(el), clock_text(eta),
                     c.instances[a.run.instance].name, c.solvers[a.run.solver].label, a.run.rcc, a.run.seed, st, what);
        }
        active.erase(active.begin() + static_cast<std::ptrdiff_t>(k));
        continue;
      }
      auto now = Clock::now();
      double el = std::chrono::duration<double>(now - a.start).count();
      if (c.memory_limit_mb && now >= a.next_poll) {
        a.peak_mb = std::max(a.peak_mb, group_rss_mb(a.pid));
        a.next_poll = now + std::chrono::milliseconds(50);
        if (a.peak_mb > *c.memory_limit_mb && a.killed.empty()) {
          a.killed = "MEMORY";
          ::kill(-a.pid, SIGKILL);
        }
      }
      if (el > a.deadline_s && a.killed.empty()) {
        a.killed = "TIMEOUT";
        ::kill(-a.pid, SIGKILL);
      }
      ++k;
    }
  }
  if (g_interrupted.load()) {
    for (auto& a : active) {
      ::kill(-a.pid, SIGKILL);
      ::waitpid(a.pid, nullptr, 0);
    }
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);
    fmt::print(stderr, "compare: interrupted: {} run(s) recorded; the same command resumes the rest\n", finished);
    sum.done = finished;
    sum.interrupted = true;
    return sum;
  }
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  sum.done = finished;
  if (!sharded) {
    // Complete: the records in their canonical order (they were appended in
    // completion order, which depends on -j), replaced atomically.
    writers.clear();
    const std::string path = (dir / "results.jsonl").string();
    std::vector<json> all = read_records(path, false).records;
    sort_records(all);
    write_records(all, path);
  }
  if (!opt.quiet)
    fmt::print(stderr, "compare: {} runs done, {} failed, {} skipped (already recorded); results in {}\n", finished,
               sum.failed, sum.skipped, sharded ? (dir / "shards").string() : (dir / "results.jsonl").string());
  return sum;
}

}  // namespace vp
