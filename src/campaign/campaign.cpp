#include "campaign/campaign.hpp"

#include <fmt/format.h>
#include <glob.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/json.hpp"
#include "instance/formats.hpp"
#include "mesh/scenes.hpp"
#include "views/views.hpp"
#include "solvers/solver.hpp"

namespace vp {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Ctx {
  const std::string& file;
  [[noreturn]] void fail(const std::string& where, const std::string& reason) const {
    throw InputError(file, where, reason);
  }
};

void check_keys(const Ctx& c, const json& obj, const std::string& where, const std::set<std::string>& allowed) {
  if (!obj.is_object()) c.fail(where, "expected a JSON object");
  for (const auto& [k, v] : obj.items())
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      c.fail(where, fmt::format("unknown key \"{}\" (allowed: {})", k, list));
    }
}

double number(const Ctx& c, const json& v, const std::string& where, double lo, double hi) {
  if (!v.is_number()) c.fail(where, "expected a number");
  double x = v.get<double>();
  if (!std::isfinite(x) || x < lo || x > hi) c.fail(where, fmt::format("{} is outside [{}, {}]", x, lo, hi));
  return x;
}

std::string text(const Ctx& c, const json& v, const std::string& where) {
  if (!v.is_string() || v.get<std::string>().empty()) c.fail(where, "expected a non-empty string");
  return v.get<std::string>();
}

// rcc: 0.99 | [0.9, 1.0] | {"from": 0.9, "to": 1.0, "step": 0.01}
std::vector<double> rcc_list(const Ctx& c, const json& v, const std::string& where) {
  std::vector<double> out;
  auto one = [&](const json& x, const std::string& w) {
    double r = number(c, x, w, 0, 1);
    if (r <= 0) c.fail(w, "rcc must be in (0, 1]");
    out.push_back(r);
  };
  if (v.is_number())
    one(v, where);
  else if (v.is_array() && !v.empty())
    for (std::size_t i = 0; i < v.size(); ++i) one(v[i], fmt::format("{}[{}]", where, i));
  else if (v.is_object()) {
    check_keys(c, v, where, {"from", "to", "step"});
    if (!v.contains("from") || !v.contains("to") || !v.contains("step"))
      c.fail(where, "a range needs from, to and step");
    double a = number(c, v["from"], where + ".from", 0, 1), b = number(c, v["to"], where + ".to", 0, 1);
    double st = number(c, v["step"], where + ".step", 1e-6, 1);
    if (a <= 0 || b < a) c.fail(where, "need 0 < from <= to <= 1");
    // Rounded to 1e-9 so 0.9 + 7 * 0.01 prints as 0.97, not 0.9700000000000001.
    for (int k = 0;; ++k) {
      double r = std::round((a + k * st) * 1e9) / 1e9;
      if (r > b + 1e-12) break;
      out.push_back(r);
    }
  } else
    c.fail(where, "expected a number, a non-empty array or {from, to, step}");
  return out;
}

std::vector<std::string> expand_glob(const Ctx& c, const std::string& pattern, const std::string& where, bool optional,
                                     std::vector<std::string>& skipped) {
  bool is_glob = pattern.find_first_of("*?[") != std::string::npos;
  if (!is_glob) {
    if (fs::is_regular_file(pattern)) return {pattern};
    if (optional) {
      skipped.push_back(fmt::format("{}: {} is absent (optional, skipped)", where, pattern));
      return {};
    }
    if (fs::exists(pattern)) c.fail(where, pattern + " is not a regular file");
    c.fail(where, pattern + " does not exist");
  }
  glob_t g{};
  int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<std::string> out;
  if (rc == 0)
    for (std::size_t i = 0; i < g.gl_pathc; ++i)
      if (fs::is_regular_file(g.gl_pathv[i])) out.emplace_back(g.gl_pathv[i]);
  ::globfree(&g);
  std::sort(out.begin(), out.end());
  if (out.empty()) {
    if (optional)
      skipped.push_back(fmt::format("{}: no file matches {} (optional, skipped)", where, pattern));
    else
      c.fail(where, "no file matches " + pattern);
  }
  return out;
}

std::string resolve(const std::string& base, const std::string& p) {
  fs::path q(p);
  return q.is_absolute() ? p : (fs::path(base) / q).lexically_normal().string();
}

void read_extract_options(const Ctx& c, const json& e, const std::string& w, ExtractSpec& s) {
  if (e.contains("views")) s.views = text(c, e["views"], w + ".views");
  if (e.contains("camera")) s.camera = text(c, e["camera"], w + ".camera");
  if (e.contains("sampling")) {
    try {
      s.options.mode = parse_sampling_mode(text(c, e["sampling"], w + ".sampling"));
    } catch (const InputError& err) {
      c.fail(w + ".sampling", err.reason());
    }
  }
  if (e.contains("samples")) s.options.samples = static_cast<int>(number(c, e["samples"], w + ".samples", 1, 7));
  if (e.contains("min_fraction")) s.options.min_fraction = number(c, e["min_fraction"], w + ".min_fraction", 0, 1);
  if (e.contains("min_hits")) s.options.min_hits = static_cast<int>(number(c, e["min_hits"], w + ".min_hits", 1, 1e6));
  if (e.contains("min_clearance"))
    s.options.min_clearance = number(c, e["min_clearance"], w + ".min_clearance", -1, 1e12);
  if (e.contains("keep_inside")) {
    if (!e["keep_inside"].is_boolean()) c.fail(w + ".keep_inside", "expected true or false");
    s.options.drop_inside = !e["keep_inside"].get<bool>();
  }
  if (e.contains("detail")) s.detail = number(c, e["detail"], w + ".detail", 1e-3, 16);
  if (e.contains("seed")) s.scene_seed = static_cast<std::uint64_t>(number(c, e["seed"], w + ".seed", 0, 9e15));
}

std::string param_text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  return fmt::format("{}", v.get<double>());
}

}  // namespace

Campaign read_campaign(const std::string& path, std::size_t max_runs) {
  if (fs::is_directory(path)) throw InputError(path, "", "is a directory, expected a campaign file (JSON)");
  return parse_campaign(read_file(path), path, max_runs);
}

std::string unsafe_name(const std::string& name) {
  if (name.empty() || name.size() > 100) return "a name must have 1 to 100 characters";
  if (name == "." || name == ".." || name[0] == '.' || name[0] == '-')
    return fmt::format("\"{}\" cannot be a name: it must not start with '.' or '-'", name);
  for (unsigned char ch : name)
    if (!std::isalnum(ch) && ch != '.' && ch != '_' && ch != '-' && ch != '+')
      return "a name may hold only letters, digits and . _ - + (it becomes a file name and shell text)";
  return "";
}

std::string safe_name(const std::string& raw) {
  std::string out;
  for (unsigned char ch : raw)
    out += std::isalnum(ch) || ch == '.' || ch == '_' || ch == '-' || ch == '+' ? static_cast<char>(ch) : '_';
  while (!out.empty() && (out[0] == '.' || out[0] == '-')) out.erase(0, 1);
  if (out.size() > 100) out.resize(100);
  return out.empty() ? "instance" : out;
}

namespace {

void parse_seeds(const Ctx& c, const json& s, Campaign& camp) {
  camp.seeds.clear();
  if (s.is_number_integer()) {
    auto n = static_cast<std::uint64_t>(number(c, s, "seeds", 1, 1e6));
    for (std::uint64_t k = 1; k <= n; ++k) camp.seeds.push_back(k);
  } else if (s.is_array() && !s.empty()) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!s[i].is_number_unsigned()) c.fail(fmt::format("seeds[{}]", i), "expected a non-negative integer");
      camp.seeds.push_back(s[i].get<std::uint64_t>());
    }
    std::set<std::uint64_t> uniq(camp.seeds.begin(), camp.seeds.end());
    if (uniq.size() != camp.seeds.size()) c.fail("seeds", "duplicated seed");
  } else {
    c.fail("seeds", "expected a count or a non-empty array of seeds");
  }
}

// rcc, seeds and the limits every run shares.
void parse_limits(const Ctx& c, const json& j, Campaign& camp) {
  if (j.contains("rcc")) camp.rcc = rcc_list(c, j["rcc"], "rcc");
  if (j.contains("seeds")) parse_seeds(c, j["seeds"], camp);
  if (j.contains("time_limit")) camp.time_limit = number(c, j["time_limit"], "time_limit", 1e-3, 1e7);
  if (j.contains("iteration_limit"))
    camp.iteration_limit = static_cast<std::int64_t>(number(c, j["iteration_limit"], "iteration_limit", 1, 1e15));
  if (j.contains("timeout_grace")) camp.timeout_grace = number(c, j["timeout_grace"], "timeout_grace", 0, 1e6);
  if (j.contains("memory_limit_mb") && !j["memory_limit_mb"].is_null())
    camp.memory_limit_mb = number(c, j["memory_limit_mb"], "memory_limit_mb", 1, 1e9);
}

void one_of(const Ctx& c, const json& v, const std::string& where, const std::set<std::string>& allowed) {
  const std::string t = text(c, v, where);
  if (allowed.count(t)) return;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  c.fail(where, fmt::format("\"{}\" is not one of {}", t, list));
}

// "auto", "view:ID" or "x,y,z", as `vpbench tour --start` takes it.
void check_tour_start(const Ctx& c, const json& v) {
  const std::string t = text(c, v, "tour.start");
  if (t == "auto") return;
  if (t.rfind("view:", 0) == 0) {
    const std::string id = t.substr(5);
    if (!id.empty() && id.find_first_not_of("0123456789") == std::string::npos) return;
  } else {
    std::istringstream in(t);
    double x, y, z;
    char c1 = 0, c2 = 0;
    if (in >> x >> c1 >> y >> c2 >> z && c1 == ',' && c2 == ',' && (in >> std::ws).eof()) return;
  }
  c.fail("tour.start", fmt::format("\"{}\" is not auto, view:ID or x,y,z", t));
}

// The optional tour stage after each answered run: `vpbench tour` options
// (docs/cli.md) and the evaluation's speed, dwell, budget, metres_per_unit,
// every value checked here, before the first run, not by each run's tour.
json parse_tour(const Ctx& c, const json& t) {
  check_keys(
      c, t, "tour",
      {"space", "robots", "start", "closed", "objective", "planner", "safety_radius", "padding", "samples",
       "query_time", "total_time", "cell", "height_limit", "step", "budget", "metres_per_unit", "speed", "dwell"});
  for (const auto& [k, v] : t.items()) {
    const std::string w = "tour." + k;
    if (k == "space")
      one_of(c, v, w, {"aerial", "ground"});
    else if (k == "objective")
      one_of(c, v, w, {"minmax", "sum"});
    else if (k == "planner")
      one_of(c, v, w, {"prmstar", "prm", "rrtconnect", "rrtstar"});
    else if (k == "start")
      check_tour_start(c, v);
    else if (k == "closed") {
      if (!v.is_boolean()) c.fail(w, "expected true or false");
    } else if (k == "robots")
      number(c, v, w, 1, 1000);
    else
      number(c, v, w, k == "height_limit" || k == "step" || k == "budget" ? -1 : 0, 1e12);
  }
  return t;
}

// An extraction is checked as far as it can be without building it: the
// scene's name, the view generator's text (and its view file), the camera.
void check_extraction(const Ctx& c, const ExtractSpec& s, const std::string& w) {
  if (!s.scene.empty() && !is_scene(s.scene))
    c.fail(w + ".scene", fmt::format("unknown scene \"{}\" (vpbench scenes)", s.scene));
  try {
    if (!s.views.empty()) check_views_spec(s.views);
  } catch (const InputError& err) {
    c.fail(w + ".views", err.what());
  }
  try {
    if (!s.camera.empty()) check_camera_spec(s.camera);
  } catch (const InputError& err) {
    c.fail(w + ".camera", err.what());
  }
}

// The instances one entry stands for: a scene, or every file its pattern matches.
std::vector<CampaignInstance> instance_sources(const Ctx& c, const json& e, const std::string& w,
                                               const std::string& base, Campaign& camp) {
  if (e.contains("optional") && !e["optional"].is_boolean()) c.fail(w + ".optional", "expected true or false");
  const bool optional = e.contains("optional") && e["optional"].get<bool>();
  bool unit_costs = false;
  if (e.contains("costs")) {
    const std::string costs = text(c, e["costs"], w + ".costs");
    if (costs != "given" && costs != "unit") c.fail(w + ".costs", "\"given\" or \"unit\"");
    if (e.contains("scene") || e.contains("mesh"))
      c.fail(w + ".costs", "applies to \"file\" and \"orlib\" sources (extracted views cost 1 already)");
    unit_costs = costs == "unit";
  }
  std::vector<CampaignInstance> found;
  if (e.contains("scene")) {
    CampaignInstance ci;
    ci.extract = true;
    ci.spec.scene = text(c, e["scene"], w + ".scene");
    read_extract_options(c, e, w, ci.spec);
    check_extraction(c, ci.spec, w);
    return {ci};
  }
  const char* kind = e.contains("file") ? "file" : e.contains("orlib") ? "orlib" : "mesh";
  const std::string pattern = resolve(base, text(c, e[kind], w + "." + kind));
  for (const auto& f : expand_glob(c, pattern, w + "." + kind, optional, camp.skipped)) {
    CampaignInstance ci;
    if (std::string(kind) == "mesh") {
      ci.extract = true;
      ci.spec.mesh = f;
      read_extract_options(c, e, w, ci.spec);
      check_extraction(c, ci.spec, w);
    } else {
      ci.file = f;
      ci.unit_costs = unit_costs;
      if (e.contains("format")) ci.format = text(c, e["format"], w + ".format");
      try {
        parse_instance_format(ci.format);
      } catch (const InputError& err) {
        c.fail(w + ".format", err.reason());
      }
    }
    found.push_back(ci);
  }
  return found;
}

// The instance's name (given, the scene's, or the file's stem) and its key:
// what the instance is, not where it lives (its settings and its source's bytes).
void name_instance(const Ctx& c, const json& e, const std::string& w, CampaignInstance& ci) {
  if (e.contains("name"))
    ci.name = text(c, e["name"], w + ".name");
  else if (ci.extract && !ci.spec.scene.empty())
    ci.name = ci.spec.scene;
  else {
    fs::path p(ci.extract ? ci.spec.mesh : ci.file);
    ci.name = safe_name(p.extension() == ".gz" ? p.stem().stem().string() : p.stem().string());
    // OR-Library's name for the unit-cost variant (OPTIMA.tsv rows).
    if (ci.unit_costs) ci.name += "_unicost";
  }
  if (e.contains("prefix")) ci.name = text(c, e["prefix"], w + ".prefix") + ci.name;
  // Instance names become file names in the output folder.
  if (const std::string why = unsafe_name(ci.name); !why.empty())
    c.fail(w + (e.contains("prefix") ? ".prefix" : ".name"), why);
  if (ci.extract) ci.spec.name = ci.name;
  ci.key = ci.extract ? "extract:" + spec_hash(ci.spec) : "file:" + hash_hex(read_file(ci.file)) + ":" + ci.format;
  if (ci.unit_costs) ci.key = "unit-costs:" + hash_hex(ci.key);
}

// j[key], which must be a non-empty array (of `what`, for the message).
const json& non_empty_array(const Ctx& c, const json& j, const char* key, const char* what) {
  if (!j.contains(key) || !j[key].is_array() || j[key].empty())
    c.fail(key, fmt::format("expected a non-empty array of {}", what));
  return j[key];
}

void parse_instances(const Ctx& c, const json& j, const std::string& path, Campaign& camp) {
  const std::string base = fs::path(path).parent_path().string();
  const json& entries = non_empty_array(c, j, "instances", "instance sources");
  std::set<std::string> names;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const json& e = entries[i];
    const std::string w = fmt::format("instances[{}]", i);
    check_keys(c, e, w, {"file",         "orlib",    "mesh",          "scene",       "name",   "prefix",   "format",
                         "costs",        "optional", "rcc",           "views",       "camera", "sampling", "samples",
                         "min_fraction", "min_hits", "min_clearance", "keep_inside", "detail", "seed"});
    const int kinds =
        int(e.contains("file")) + int(e.contains("orlib")) + int(e.contains("mesh")) + int(e.contains("scene"));
    if (kinds != 1) c.fail(w, "give exactly one of \"file\", \"orlib\", \"mesh\", \"scene\"");
    std::optional<std::vector<double>> rcc;
    if (e.contains("rcc")) rcc = rcc_list(c, e["rcc"], w + ".rcc");
    std::vector<CampaignInstance> found = instance_sources(c, e, w, base, camp);
    if (e.contains("name") && found.size() > 1)
      c.fail(w + ".name", "a name cannot be given to a pattern matching several files");
    for (auto& ci : found) {
      ci.rcc = rcc;
      name_instance(c, e, w, ci);
      if (!names.insert(ci.name).second)
        c.fail(w, fmt::format("two instances are named \"{}\"; give one a \"name\"", ci.name));
      camp.instances.push_back(std::move(ci));
    }
  }
  if (camp.instances.empty()) c.fail("instances", "no instance found (every source optional and absent)");
}

// Parameter sweeps: an array value is a list of alternatives; the points are
// the cartesian product, in the order the keys appear sorted. swept[k]: key k
// has several values (it names the label's variant).
std::vector<std::vector<std::string>> param_points(const Ctx& c, const json& e, const std::string& w,
                                                   std::size_t max_runs, std::vector<bool>& swept) {
  std::vector<std::vector<std::string>> points{{}};
  if (!e.contains("params")) return points;
  if (!e["params"].is_object()) c.fail(w + ".params", "expected an object of parameter values");
  for (const auto& [k, v] : e["params"].items()) {
    std::vector<std::string> alts;
    if (v.is_array()) {
      if (v.empty()) c.fail(w + ".params." + k, "an empty sweep");
      for (std::size_t q = 0; q < v.size(); ++q) {
        if (!v[q].is_primitive() || v[q].is_null())
          c.fail(fmt::format("{}.params.{}[{}]", w, k, q), "expected a number, a string or true/false");
        alts.push_back(param_text(v[q]));
      }
    } else if (v.is_primitive() && !v.is_null()) {
      alts.push_back(param_text(v));
    } else {
      c.fail(w + ".params." + k, "expected a value or an array of values");
    }
    if (static_cast<double>(points.size()) * static_cast<double>(alts.size()) > static_cast<double>(max_runs))
      c.fail(w + ".params", fmt::format("the sweep expands to more than {} runs (compare --max-runs)", max_runs));
    std::vector<std::vector<std::string>> next;
    for (const auto& pt : points)
      for (const auto& a : alts) {
        auto q = pt;
        q.push_back(k + "=" + a);
        next.push_back(q);
      }
    points = std::move(next);
    swept.push_back(alts.size() > 1);
  }
  return points;
}

void parse_solvers(const Ctx& c, const json& j, std::size_t max_runs, Campaign& camp) {
  const json& entries = non_empty_array(c, j, "solvers", "solvers");
  std::set<std::string> labels;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const json& e = entries[i];
    const std::string w = fmt::format("solvers[{}]", i);
    check_keys(c, e, w, {"solver", "label", "params", "improve", "time_limit"});
    if (!e.contains("solver")) c.fail(w, "missing \"solver\"");
    const std::string name = text(c, e["solver"], w + ".solver");
    const SolverEntry* entry = nullptr;
    try {
      entry = &find_solver(name);
    } catch (const InputError& err) {
      c.fail(w + ".solver", err.reason());
    }
    if (e.contains("improve") && !e["improve"].is_boolean()) c.fail(w + ".improve", "expected true or false");
    const bool improve = e.contains("improve") && e["improve"].get<bool>();
    std::optional<double> limit;
    if (e.contains("time_limit")) limit = number(c, e["time_limit"], w + ".time_limit", 1e-3, 1e7);
    std::vector<bool> swept;
    for (const auto& pt : param_points(c, e, w, max_runs, swept)) {
      try {
        ParamSet::parse(entry->info, pt);
      } catch (const InputError& err) {
        c.fail(w + ".params", err.reason());
      }
      CampaignSolver cs;
      cs.solver = name;
      cs.params = pt;
      cs.improve = improve;
      cs.time_limit = limit;
      cs.stochastic = entry->info.caps.stochastic;
      std::string suffix;
      for (std::size_t k = 0; k < pt.size(); ++k)
        if (swept[k]) suffix += (suffix.empty() ? "" : ",") + pt[k];
      const std::string label = e.contains("label") ? text(c, e["label"], w + ".label") : name;
      cs.label = suffix.empty() ? label : label + "[" + suffix + "]";
      if (!labels.insert(cs.label).second)
        c.fail(w, fmt::format("two solver entries are labelled \"{}\"; give one a \"label\"", cs.label));
      camp.solvers.push_back(std::move(cs));
    }
  }
}

// instances x rcc x solvers x seeds, counted without expanding the runs.
void check_run_count(const Ctx& c, const Campaign& camp, std::size_t max_runs) {
  double count = 0;
  for (const auto& ci : camp.instances) {
    const double rccs = static_cast<double>(ci.rcc ? ci.rcc->size() : camp.rcc.size());
    for (const auto& cs : camp.solvers) count += rccs * static_cast<double>(cs.stochastic ? camp.seeds.size() : 1);
  }
  if (count > static_cast<double>(max_runs))
    c.fail("top level",
           fmt::format("the campaign has {:.0f} runs, more than {} (compare --max-runs)", count, max_runs));
}

}  // namespace

Campaign parse_campaign(const std::string& text_in, const std::string& path, std::size_t max_runs) {
  Ctx c{path};
  json j = parse_json(text_in, path);
  check_keys(c, j, "top level",
             {"format", "name", "description", "instances", "solvers", "rcc", "seeds", "time_limit", "iteration_limit",
              "timeout_grace", "memory_limit_mb", "tour"});
  if (!j.contains("format") || j["format"] != "vpbench-campaign/1")
    c.fail("format", "expected \"format\": \"vpbench-campaign/1\"");
  Campaign camp;
  camp.path = path;
  if (!j.contains("name")) c.fail("name", "missing the campaign name");
  camp.name = text(c, j["name"], "name");
  if (const std::string why = unsafe_name(camp.name); !why.empty()) c.fail("name", why);
  if (j.contains("description")) camp.description = text(c, j["description"], "description");
  parse_limits(c, j, camp);
  if (j.contains("tour")) camp.tour = parse_tour(c, j["tour"]);
  parse_instances(c, j, path, camp);
  parse_solvers(c, j, max_runs, camp);
  check_run_count(c, camp, max_runs);
  Fnv1a h;
  h.str(camp.name);
  for (const Run& r : expand_runs(camp)) h.str(r.id);
  camp.hash = h.hex();
  return camp;
}

double time_limit_of(const Campaign& c, const Run& r) { return c.solvers[r.solver].time_limit.value_or(c.time_limit); }

double kill_after_s(const Campaign& c, const Run& r) { return time_limit_of(c, r) * 1.1 + c.timeout_grace; }

std::vector<Run> expand_runs(const Campaign& c) {
  std::vector<Run> runs;
  for (std::size_t i = 0; i < c.instances.size(); ++i) {
    const auto& rccs = c.instances[i].rcc ? *c.instances[i].rcc : c.rcc;
    for (std::size_t s = 0; s < c.solvers.size(); ++s)
      for (double r : rccs)
        for (std::size_t k = 0; k < (c.solvers[s].stochastic ? c.seeds.size() : 1); ++k) {
          Run run{"", i, s, r, c.seeds[k]};
          Fnv1a h;
          h.str("vpbench-run/1");
          h.str(c.instances[i].key);
          h.str(c.solvers[s].solver);
          for (const auto& p : c.solvers[s].params) h.str(p);
          h.u64(c.solvers[s].improve ? 1 : 0);
          h.f64(r);
          h.u64(run.seed);
          h.f64(time_limit_of(c, run));
          h.f64(c.memory_limit_mb.value_or(0));
          h.str(c.tour.is_null() ? "" : c.tour.dump());
          run.id = h.hex();
          runs.push_back(run);
        }
  }
  return runs;
}

}  // namespace vp
