#include "campaign/outcome.hpp"

#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "campaign/records.hpp"
#include "solution/verify.hpp"

namespace vp {

namespace fs = std::filesystem;
using nlohmann::json;

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

json new_record(const Campaign& c, const Run& r, const RecordContext& ctx, const RunExit& e,
                const std::string& log_rel) {
  const auto& ci = c.instances[r.instance];
  const auto& cs = c.solvers[r.solver];
  json rec = {{"format", "vpbench-record/1"},
              {"campaign", c.name},
              {"campaign_hash", c.hash},
              {"run_id", r.id},
              {"instance", ci.name},
              {"instance_key", ci.key},
              {"instance_fingerprint", nullptr},
              {"solver", cs.solver},
              {"label", cs.label},
              {"params", json::object()},
              {"improve", cs.improve},
              {"rcc", r.rcc},
              {"seed", r.seed},
              {"time_limit", time_limit_of(c, r)},
              {"status", "ERROR"},
              {"objective", nullptr},
              {"views", nullptr},
              {"coverage", nullptr},
              {"lower_bound", nullptr},
              {"time_s", nullptr},
              {"time_to_best_s", nullptr},
              {"wall_s", e.wall_s},
              {"memory_peak_mb", e.peak_mb},
              {"host", ctx.host},
              {"machine", ctx.machine},
              {"vpbench_version", ctx.version},
              {"commit", ctx.commit},
              {"started", nullptr},
              {"solution", nullptr},
              {"log", log_rel},
              {"message", ""}};
  for (const auto& p : cs.params) {
    auto eq = p.find('=');
    rec["params"][p.substr(0, eq)] = p.substr(eq + 1);
  }
  return rec;
}

namespace {

// A sanitizer build reports a crash and exits with status 1: its report's
// first line, or empty when the log holds none.
std::string sanitizer_report(const std::string& log) {
  std::ifstream in(log);
  for (std::string l; std::getline(in, l);)
    if (l.find("ERROR: AddressSanitizer") != std::string::npos || l.find("runtime error:") != std::string::npos)
      return l;
  return {};
}

}  // namespace

bool classify_exit(json& rec, const Campaign& c, const RunExit& e, const std::string& log,
                   const std::string& solution) {
  if (!e.killed.empty()) {
    rec["status"] = e.killed;
    rec["message"] =
        e.killed == "TIMEOUT"
            ? fmt::format("killed after {:.1f} s (limit {} s + grace)", e.wall_s, rec["time_limit"].get<double>())
            : fmt::format("killed at {:.0f} MB resident (limit {} MB)", e.peak_mb, *c.memory_limit_mb);
    return false;
  }
  if (c.memory_limit_mb && e.peak_mb > *c.memory_limit_mb) {
    // Over the limit, but finished between two polls: the peak wait4
    // reports decides, so the outcome does not depend on polling luck.
    rec["status"] = "MEMORY";
    rec["message"] = fmt::format("peak {:.0f} MB resident (limit {} MB)", e.peak_mb, *c.memory_limit_mb);
    return false;
  }
  if (WIFSIGNALED(e.wstatus)) {
    rec["status"] = "CRASH";
    rec["message"] = fmt::format("terminated by signal {} ({})", WTERMSIG(e.wstatus), ::strsignal(WTERMSIG(e.wstatus)));
    return false;
  }
  const int code = WEXITSTATUS(e.wstatus);
  if (code != 0 && code != 1) {
    const std::string last = last_line(log);
    rec["status"] = last.find("out of memory") != std::string::npos ? "MEMORY" : "ERROR";
    rec["message"] = fmt::format("exit status {}: {}", code, last);
    return false;
  }
  if (!fs::exists(solution)) {
    const std::string report = sanitizer_report(log);
    rec["status"] = report.empty() ? "ERROR" : "CRASH";
    rec["message"] = report.empty() ? fmt::format("exit status {} but no solution file", code) : report;
    return false;
  }
  return true;
}

namespace {

// An alternative answer (the RL agents' best in training: Kaba's "at least
// as good as greedy"), verified like the answer, with its own time.
json verified_alternative(const Instance& inst, const Solution& sol, const AlternativeAnswer& alt) {
  const Verdict v = verify_alternative(inst, sol, alt);
  return {{"objective", v.objective},
          {"views", alt.selected.size()},
          {"coverage", v.coverage},
          {"time_s", alt.time_s},
          {"verified", v.ok}};
}

// Time of the first trace point as good as the verified objective.
double time_to_best(const Solution& sol, double objective) {
  for (const auto& tp : sol.trace)
    if (std::isfinite(tp.objective) && tp.objective <= objective + 1e-9) return tp.time_s;
  return sol.time_s;
}

}  // namespace

void add_verified_answer(json& rec, const Instance& inst, const Solution& sol, const std::string& solution_rel) {
  const Verdict v = verify(inst, sol);
  rec["instance_fingerprint"] = inst.fingerprint();
  rec["solution"] = solution_rel;
  rec["lower_bound"] = sol.lower_bound ? json(*sol.lower_bound) : json(nullptr);
  rec["certified_bound"] = v.certified_bound ? json(*v.certified_bound) : json(nullptr);
  rec["bound_proof"] = sol.bound_proof;
  rec["time_s"] = sol.time_s;
  rec["params"] = sol.params;
  // The verifier's own figures, not the solver's.
  rec["objective"] = v.objective;
  rec["views"] = sol.selected.size();
  rec["coverage"] = v.coverage;
  rec["time_to_best_s"] = time_to_best(sol, v.objective);
  for (const AlternativeAnswer& alt : sol.alternatives) rec[alt.name] = verified_alternative(inst, sol, alt);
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
  } else if (sol.extra.contains("warnings")) {
    std::string text;
    for (const auto& w : sol.extra["warnings"]) text += (text.empty() ? "" : "; ") + w.get<std::string>();
    rec["message"] = text;
  }
}

void scrub_execution_fields(json& rec) {
  for (const char* k : {"time_s", "time_to_best_s", "wall_s", "memory_peak_mb"})
    if (!rec[k].is_null()) rec[k] = 0;
  rec["host"] = "";
  rec["machine"] = "";
  rec["started"] = "";
  if (rec.contains("tour") && rec["tour"].contains("planning_s")) rec["tour"]["planning_s"] = 0;
}

}  // namespace vp
