#include "solution/solution.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/json.hpp"
#include "core/names.hpp"

namespace vp {

static constexpr const char* kFormat = "vpbench-solution/1";

static constexpr NameTable<SolveStatus, 6> kStatusNames{{{SolveStatus::Optimal, "optimal"},
                                                         {SolveStatus::Feasible, "feasible"},
                                                         {SolveStatus::Infeasible, "infeasible"},
                                                         {SolveStatus::TimeLimit, "time_limit"},
                                                         {SolveStatus::Interrupted, "interrupted"},
                                                         {SolveStatus::Error, "error"}}};

std::string to_string(SolveStatus s) { return name_of(kStatusNames, s, "error"); }

SolveStatus parse_solve_status(const std::string& s) {
  if (const auto st = value_of(kStatusNames, s)) return *st;
  throw InputError("", "", fmt::format("unknown status '{}'", s));
}

static nlohmann::json num_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

static nlohmann::json view_ids(const std::vector<ViewId>& views) {
  auto a = nlohmann::json::array();
  for (ViewId v : views) a.push_back(v.value());
  return a;
}

nlohmann::json to_json(const Solution& s) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["instance"] = s.instance;
  j["instance_fingerprint"] = s.instance_fingerprint;
  j["solver"] = s.solver;
  j["params"] = s.params;
  j["seed"] = s.seed;
  j["status"] = to_string(s.status);
  j["selected"] = view_ids(s.selected);
  j["objective"] = s.objective;
  j["coverage"] = s.coverage;
  j["rcc"] = s.rcc;
  j["lower_bound"] = s.lower_bound ? nlohmann::json(*s.lower_bound) : nlohmann::json(nullptr);
  if (s.certificate) {
    auto mult = nlohmann::json::array();
    for (const auto& [f, u] : s.certificate->multipliers) mult.push_back({f.value(), u});
    j["bound_certificate"] = {{"kind", "lagrangian"}, {"value", s.certificate->value}, {"multipliers", mult}};
  }
  if (!s.bound_proof.empty()) j["bound_proof"] = s.bound_proof;
  j["time_s"] = s.time_s;
  auto tr = nlohmann::json::array();
  for (const auto& p : s.trace)
    tr.push_back(
        {num_or_null(p.time_s), num_or_null(p.objective), p.bound ? num_or_null(*p.bound) : nlohmann::json(nullptr)});
  j["trace"] = tr;
  if (!s.alternatives.empty()) {
    auto alts = nlohmann::json::array();
    for (const auto& a : s.alternatives)
      alts.push_back({{"name", a.name},
                      {"selected", view_ids(a.selected)},
                      {"objective", a.objective},
                      {"coverage", a.coverage},
                      {"time_s", a.time_s}});
    j["alternatives"] = alts;
  }
  for (const auto& [k, v] : s.extra.items()) j[k] = v;
  return j;
}

void drop_measurements(Solution& s) {
  s.time_s = 0;
  for (auto& p : s.trace) p.time_s = 0;
  for (auto& a : s.alternatives) a.time_s = 0;
  s.extra.erase("timing");
  // What happened to the execution rather than the answer: a solver child
  // that stalled or died and was run again (said on stderr as well).
  s.extra.erase("warnings");
}

template <class Bad>
static BoundCertificate certificate_from_json(const nlohmann::json& c, const Bad& bad) {
  const char* field = "bound_certificate";
  if (!c.is_object()) bad(field, "must be an object");
  if (!c.contains("kind") || c["kind"] != "lagrangian") bad(field, "kind must be \"lagrangian\"");
  if (!c.contains("value") || !c["value"].is_number() || !std::isfinite(c["value"].get<double>()))
    bad(field, "value must be a finite number");
  if (!c.contains("multipliers") || !c["multipliers"].is_array()) bad(field, "multipliers must be an array");
  BoundCertificate cert;
  cert.value = c["value"].get<double>();
  const auto& mult = c["multipliers"];
  for (std::size_t k = 0; k < mult.size(); ++k) {
    const auto& e = mult[k];
    if (!e.is_array() || e.size() != 2 || !e[0].is_number_integer() || !e[1].is_number())
      bad(field, fmt::format("multiplier {} is not [face, value]", k));
    const auto f = e[0].get<std::int64_t>();
    const double u = e[1].get<double>();
    if (f < 0 || f > std::numeric_limits<std::int32_t>::max())
      bad(field, fmt::format("multiplier {}: face {} is not a valid id", k, f));
    if (!std::isfinite(u) || u < 0) bad(field, fmt::format("multiplier {}: value {} is not finite and >= 0", k, u));
    cert.multipliers.emplace_back(FaceId(static_cast<std::int32_t>(f)), u);
  }
  return cert;
}

template <class Bad>
static std::vector<ViewId> view_ids_from_json(const nlohmann::json& sel, const std::string& field, const Bad& bad) {
  if (!sel.is_array()) bad(field, "must be an array of view ids");
  std::vector<ViewId> views;
  for (std::size_t i = 0; i < sel.size(); ++i) {
    if (!sel[i].is_number_integer()) bad(field, fmt::format("entry {} is not an integer", i));
    auto v = sel[i].get<std::int64_t>();
    if (v < 0 || v > std::numeric_limits<std::int32_t>::max())
      bad(field, fmt::format("entry {} ({}) is not a valid view id", i, v));
    views.push_back(ViewId(static_cast<std::int32_t>(v)));
  }
  return views;
}

template <class Bad>
static std::vector<AlternativeAnswer> alternatives_from_json(const nlohmann::json& alts, const Bad& bad) {
  if (!alts.is_array()) bad("alternatives", "must be an array");
  std::vector<AlternativeAnswer> out;
  for (std::size_t i = 0; i < alts.size(); ++i) {
    const std::string field = fmt::format("alternatives[{}]", i);
    const auto& a = alts[i];
    if (!a.is_object()) bad(field, "must be an object");
    AlternativeAnswer alt;
    if (!a.contains("name") || !a["name"].is_string()) bad(field + ".name", "must be a string");
    alt.name = a["name"].get<std::string>();
    alt.selected =
        view_ids_from_json(a.contains("selected") ? a["selected"] : nlohmann::json(), field + ".selected", bad);
    const std::pair<const char*, double*> numbers[] = {
        {"objective", &alt.objective}, {"coverage", &alt.coverage}, {"time_s", &alt.time_s}};
    for (const auto& [key, value] : numbers) {
      const nlohmann::json& x = a.contains(key) ? a[key] : nlohmann::json();
      if (!x.is_number() || !std::isfinite(x.template get<double>())) bad(field + "." + key, "must be a finite number");
      *value = x.template get<double>();
    }
    out.push_back(std::move(alt));
  }
  return out;
}

Solution solution_from_json(const nlohmann::json& j, const std::string& src) {
  auto bad = [&](const std::string& field, const std::string& why) {
    throw InputError(src, "field \"" + field + "\"", why);
  };
  if (!j.is_object()) throw InputError(src, "", "a solution must be a JSON object");
  auto need = [&](const char* k) -> const nlohmann::json& {
    if (!j.contains(k)) bad(k, "missing");
    return j[k];
  };
  const auto& fmt_ = need("format");
  if (!fmt_.is_string() || fmt_.get<std::string>() != kFormat) bad("format", fmt::format("expected \"{}\"", kFormat));
  Solution s;
  auto str = [&](const char* k) {
    const auto& v = need(k);
    if (!v.is_string()) bad(k, "must be a string");
    return v.get<std::string>();
  };
  auto num = [&](const char* k) {
    const auto& v = need(k);
    if (!v.is_number()) bad(k, "must be a number");
    double d = v.get<double>();
    if (!std::isfinite(d)) bad(k, "must be finite");
    return d;
  };
  s.instance = str("instance");
  s.instance_fingerprint = str("instance_fingerprint");
  s.solver = str("solver");
  s.params = need("params");
  if (!s.params.is_object()) bad("params", "must be an object");
  const auto& seed = need("seed");
  if (!seed.is_number_unsigned()) bad("seed", "must be a non-negative integer");
  s.seed = seed.get<std::uint64_t>();
  try {
    s.status = parse_solve_status(str("status"));
  } catch (const InputError& e) {
    bad("status", e.reason());
  }
  s.selected = view_ids_from_json(need("selected"), "selected", bad);
  s.objective = num("objective");
  s.coverage = num("coverage");
  s.rcc = num("rcc");
  const auto& lb = need("lower_bound");
  if (!lb.is_null()) {
    if (!lb.is_number()) bad("lower_bound", "must be a number or null");
    s.lower_bound = lb.get<double>();
  }
  s.time_s = num("time_s");
  if (j.contains("bound_certificate")) s.certificate = certificate_from_json(j["bound_certificate"], bad);
  if (j.contains("bound_proof")) {
    if (!j["bound_proof"].is_string()) bad("bound_proof", "must be a string");
    s.bound_proof = j["bound_proof"].get<std::string>();
  }
  if (j.contains("alternatives")) s.alternatives = alternatives_from_json(j["alternatives"], bad);
  static const char* known[] = {"format",      "instance",    "instance_fingerprint",
                                "solver",      "params",      "seed",
                                "status",      "selected",    "objective",
                                "coverage",    "rcc",         "lower_bound",
                                "time_s",      "trace",       "bound_certificate",
                                "bound_proof", "alternatives"};
  for (const auto& [k, v] : j.items())
    if (std::find(std::begin(known), std::end(known), k) == std::end(known)) s.extra[k] = v;
  if (j.contains("trace") && j["trace"].is_array())
    for (const auto& p : j["trace"])
      if (p.is_array() && p.size() == 3 && p[0].is_number())
        s.trace.push_back({p[0].get<double>(), p[1].is_number() ? p[1].get<double>() : std::nan(""),
                           p[2].is_number() ? std::optional<double>(p[2].get<double>()) : std::nullopt});
  return s;
}

void write_solution(const Solution& s, const std::string& path) {
  std::string text = to_json(s).dump(2) + "\n";
  write_file_atomic(path, [&](std::ostream& out) { out << text; });
}

Solution read_solution(const std::string& path) {
  std::string text = read_file(path);
  return solution_from_json(parse_json(text, path), path);
}

}  // namespace vp
