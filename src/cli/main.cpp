// The vpbench command line: the only translation unit that includes CLI11
// (it is slow to compile). Options are parsed into the Args structs of
// commands.hpp; the verbs themselves live in commands*.cpp.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <exception>
#include <functional>
#include <memory>
#include <variant>
#include <vector>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/memory.hpp"

// The last word of a failed command: written with stdio's own calls, whose
// failure (stderr on a full device) is ignored rather than thrown from a
// handler, which would abort.
static void say_error(const char* prefix, const char* what) noexcept {
  std::fputs(prefix, stderr);
  std::fputs(what, stderr);
  std::fputs("\n", stderr);
}

// Levenshtein distance, for "did you mean".
static std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// After a parse error: the nearest verb to an unknown first word, or the
// nearest option of the verb to an unknown --option (distance <= 2).
static void suggest(CLI::App& app, int argc, char** argv) {
  auto nearest = [](const std::string& word, const std::vector<std::string>& names) {
    std::string best;
    std::size_t d = 3;
    for (const auto& n : names)
      if (const std::size_t e = edit_distance(word, n); e < d) d = e, best = n;
    return best;
  };
  if (argc < 2) return;
  const std::string verb = argv[1];
  std::vector<std::string> verbs;
  for (const auto* sub : app.get_subcommands([](CLI::App*) { return true; })) verbs.push_back(sub->get_name());
  CLI::App* sub = nullptr;
  for (auto* c : app.get_subcommands([](CLI::App*) { return true; }))
    if (c->get_name() == verb) sub = c;
  if (!sub) {
    if (verb.rfind("-", 0) != 0)
      if (const std::string s = nearest(verb, verbs); !s.empty()) say_error("vpbench: did you mean: ", s.c_str());
    return;
  }
  std::vector<std::string> options;
  for (const CLI::App* owner : {static_cast<const CLI::App*>(sub), static_cast<const CLI::App*>(&app)})
    for (const auto* o : owner->get_options())
      for (const auto& l : o->get_lnames()) options.push_back("--" + l);
  for (int k = 2; k < argc; ++k) {
    std::string word = argv[k];
    if (word.rfind("--", 0) != 0) continue;
    word = word.substr(0, word.find('='));
    if (std::find(options.begin(), options.end(), word) != options.end()) continue;
    if (const std::string s = nearest(word, options); !s.empty()) say_error("vpbench: did you mean: ", s.c_str());
    return;
  }
}

namespace {

// Seeds are unsigned 64-bit: "-3" would wrap around to 2^64 - 3.
const CLI::Validator& seed_check() {
  static const CLI::Validator check(
      [](std::string& v) {
        const bool digits = !v.empty() && v.size() <= 20 && v.find_first_not_of("0123456789") == std::string::npos;
        return digits ? std::string() : std::string("a seed is an integer from 0 to 2^64 - 1");
      },
      "SEED");
  return check;
}

// A verb: its subcommand, and what runs when it is the one given. Each
// add_<verb> function registers its options into Args it owns.
struct Verb {
  CLI::App* command;
  std::function<int()> run;
};

// One row of the run-option table registered with CLI11, by the field's type.
CLI::Option* add_run_option(CLI::App* c, const vp::RunField& f, bool& v) {
  if (!f.negated) return c->add_flag(f.flag, v, f.help);
  return c->add_flag_callback(
      f.flag, [&v] { v = false; }, f.help);
}
CLI::Option* add_run_option(CLI::App* c, const vp::RunField& f, std::uint64_t& v) {
  return c->add_option(f.flag, v, f.help)->check(seed_check())->capture_default_str();
}
CLI::Option* add_run_option(CLI::App* c, const vp::RunField& f, std::vector<std::string>& v) {
  return c->add_option(f.flag, v, f.help);
}
template <class Value>
CLI::Option* add_run_option(CLI::App* c, const vp::RunField& f, Value& v) {
  return c->add_option(f.flag, v, f.help)->capture_default_str();
}

// The options of one run, from the one table of them (solvers/run_spec.hpp).
void add_run_options(CLI::App* c, vp::RunSpec& spec) {
  for (const auto& f : vp::run_fields()) {
    CLI::Option* o = std::visit([&](auto member) { return add_run_option(c, f, spec.*member); }, f.member);
    if (f.required) o->required();
  }
}

// vpbench demo
std::vector<Verb> add_demo(CLI::App& app) {
  auto a = std::make_shared<vp::cli::DemoArgs>();
  auto* demo_c = app.add_subcommand("demo",
                                    "Run the main job end to end on an embedded scene: scene -> views -> "
                                    "extraction -> instance -> solvers -> verification");
  demo_c->add_option("--scene", a->scene, "Embedded scene")->capture_default_str();
  demo_c->add_option("-o,--output-dir", a->output_dir, "Folder for the files it writes")->capture_default_str();
  demo_c->add_option("--time-limit", a->time_limit, "Seconds per solver run")->capture_default_str();

  return {{demo_c, [a] { return vp::cli::demo(*a); }}};
}

// vpbench scene, vpbench scenes
std::vector<Verb> add_scene(CLI::App& app) {
  auto a = std::make_shared<vp::cli::SceneArgs>();
  auto* scene_c =
      app.add_subcommand("scene", "Write an embedded procedural scene as a mesh file (.ply .obj .off .stl)");
  scene_c->add_option("name", a->name, "Scene name (see `vpbench scenes`)")->required();
  scene_c->add_option("-o,--output", a->output, "Output mesh file")->required();
  scene_c->add_option("--detail", a->detail, "Resolution multiplier in (0, 16]")->capture_default_str();
  scene_c->add_option("--seed", a->seed, "Seed for scenes with random parts")
      ->check(seed_check())
      ->capture_default_str();
  scene_c->add_flag("--ascii", a->ascii, "ASCII instead of binary PLY");
  scene_c
      ->add_option("--up", a->up,
                   "The written file's up axis x|y|z|-x|-y|-z: the Z-up scene turned so that its up is this axis "
                   "(y: as most OBJ exports)")
      ->capture_default_str();
  auto* scenes_c = app.add_subcommand("scenes", "List the embedded procedural scenes");

  return {{scene_c, [a] { return vp::cli::scene(*a); }}, {scenes_c, [] { return vp::cli::scenes(); }}};
}

// vpbench extract
std::vector<Verb> add_extract(CLI::App& app) {
  auto a = std::make_shared<vp::cli::ExtractArgs>();
  auto* ex_c =
      app.add_subcommand("extract", "Build a set-cover instance: candidate views x camera x Embree visibility");
  ex_c->add_option("mesh", a->mesh, "Mesh file (any format assimp reads)");
  ex_c->add_option("--scene", a->scene, "Use an embedded scene instead of a mesh file");
  ex_c->add_option("--detail", a->detail, "Scene resolution multiplier")->capture_default_str();
  ex_c->add_option("--scene-seed", a->scene_seed, "Scene seed")->check(seed_check())->capture_default_str();
  ex_c->add_option("--views", a->views,
                   "Candidate views: sphere:N[,radius=F] | hemisphere:N[,radius=F,min_elevation=DEG] | "
                   "normals:N[,standoff=D,seed=S] | grid:spacing=D,height=H,yaw=K,pitch=A;B | file:PATH "
                   "(default: the scene's own, else sphere:300); each but file takes up=AXIS too");
  ex_c->add_option("--up", a->up,
                   "The scene's up axis x|y|z|-x|-y|-z for the view generator (upper hemisphere, horizontal grid, "
                   "camera roll): adds up=AXIS to --views (default z)")
      ->check(CLI::IsMember({"x", "y", "z", "-x", "-y", "-z"}));
  ex_c->add_option("--camera", a->camera,
                   "Camera: hfov=60,vfov=45,near=AUTO,far=AUTO,incidence=70,width=128,height=96 "
                   "(degrees; near/far default to 0.01 and 4 x bounding radius)");
  ex_c->add_option("--sampling", a->sampling, "faces (sample points per face) or pixels (one ray per pixel)")
      ->check(CLI::IsMember({"faces", "pixels"}))
      ->capture_default_str();
  ex_c->add_option("--samples", a->samples, "Sample points per face, 1 (centroid) to 7")->capture_default_str();
  ex_c->add_option("--min-fraction", a->min_fraction, "Fraction of a face's samples that must be seen")
      ->capture_default_str();
  ex_c->add_option("--min-hits", a->min_hits, "Pixel rays a face needs (pixels mode)")->capture_default_str();
  ex_c->add_option("--min-clearance", a->min_clearance, "Drop views closer than this to the surface (default: near)");
  ex_c->add_flag("--keep-inside", a->keep_inside, "Keep views inside a closed mesh's solid");
  ex_c->add_option("-j,--threads", a->threads, "Threads (0 = all cores); output is identical for any count")
      ->capture_default_str();
  ex_c->add_option("-o,--output", a->output, "Output instance file: .vpi (text) or .vpb / .vpb.gz (binary)")
      ->required();
  ex_c->add_flag("-q,--quiet", a->quiet, "No summary and no progress on stderr");
  ex_c->add_option("--shard", a->shard,
                   "I/N: only the I-th of N equal ranges of the candidate views, a part for `vpbench join`");
  ex_c->add_option("--shards", a->shards, "N: with --emit-jobs / --emit-slurm, split the extraction into N shard jobs");
  ex_c->add_option("--emit-jobs", a->emit_jobs,
                   "Write the --shards jobs, one shell command a line (GNU parallel), instead of extracting");
  ex_c->add_option("--emit-slurm", a->emit_slurm,
                   "Write the --shards jobs as a Slurm array script instead of extracting");

  return {{ex_c, [a] { return vp::cli::extract(*a); }}};
}

// vpbench join
std::vector<Verb> add_join(CLI::App& app) {
  auto a = std::make_shared<vp::cli::JoinArgs>();
  auto* join_c = app.add_subcommand(
      "join", "Join the shards of a split extraction (extract --shard I/N) into the instance one run writes");
  join_c->add_option("parts", a->parts, "Every shard's file, in any order")->required();
  join_c->add_option("-o,--output", a->output, "Output instance file: .vpi or .vpb")->required();
  join_c->add_flag("-q,--quiet", a->quiet, "No summary on stderr");
  return {{join_c, [a] { return vp::cli::join(*a); }}};
}

// vpbench info
std::vector<Verb> add_info(CLI::App& app) {
  auto a = std::make_shared<vp::cli::InfoArgs>();
  auto* info_c = app.add_subcommand("info", "Describe an instance: views, faces, nonzeros, areas, per-view statistics");
  info_c->add_option("instance", a->instance, "Instance file (.vpi, OR-Library scp/rail, .gz)")->required();
  info_c->add_option("--format", a->format, "auto, vpi, vpb, orlib, rail")->capture_default_str();
  info_c->add_flag("--json", a->json, "Print JSON instead of text");
  info_c->add_flag("--reductions", a->reductions,
                   "Also apply the exact reductions (merged, dominated rows and columns; reduced-cost fixing against "
                   "greedy's cover with the LP's duals) and report the sizes after each");
  info_c->add_option("--rcc", a->rcc, "Coverage target for --reductions, in (0, 1]")->capture_default_str();

  return {{info_c, [a, info_c] {
             if (info_c->count("--rcc") > 0 && !a->reductions)
               throw vp::InputError("", "", "--rcc applies to --reductions only");
             return vp::cli::info(*a);
           }}};
}

// vpbench convert
std::vector<Verb> add_convert(CLI::App& app) {
  auto a = std::make_shared<vp::cli::ConvertArgs>();
  auto* conv_c = app.add_subcommand("convert",
                                    "Convert an instance: native format, OR-Library scp, or its exact "
                                    "integer program as MPS or CPLEX-LP (any MIP solver reads them)");
  conv_c->add_option("input", a->input, "Input instance")->required();
  conv_c->add_option("output", a->output, "Output file")->required();
  conv_c
      ->add_option("--to", a->to,
                   "vpi, vpb, orlib, mps or lp (default: from the output's extension .vpi .vpb .vpb.gz .scp .mps .lp)")
      ->check(CLI::IsMember({"vpi", "vpb", "orlib", "mps", "lp"}));
  conv_c->add_option("--rcc", a->rcc, "mps/lp: coverage target in (0, 1]; below 1 the partial-cover model")
      ->capture_default_str();
  conv_c->add_option("--from", a->from, "auto, vpi, vpb, orlib, rail")->capture_default_str();

  return {{conv_c, [a, conv_c] {
             a->rcc_given = conv_c->count("--rcc") > 0;
             return vp::cli::convert(*a);
           }}};
}

// vpbench solvers
std::vector<Verb> add_solvers(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  auto* solvers_c = app.add_subcommand("solvers", "List every registered solver with its parameters and capabilities");
  solvers_c->add_flag("--json", *json, "Print JSON");

  return {{solvers_c, [json] { return vp::cli::solvers(*json); }}};
}

// vpbench solve
std::vector<Verb> add_solve(CLI::App& app) {
  auto a = std::make_shared<vp::cli::SolveArgs>();
  auto* solve_c =
      app.add_subcommand("solve", "Solve an instance with one solver; the answer is verified before it is written");
  solve_c->add_option("instance", a->instance, "Instance file")->required();
  add_run_options(solve_c, a->run);
  solve_c->add_option("--format", a->format, "auto, vpi, vpb, orlib, rail")->capture_default_str();
  solve_c->add_flag("--reproducible", a->reproducible,
                    "Write times as 0 (time_s, trace, timing) and leave out the execution's warnings: same seed and "
                    "--iteration-limit -> byte-identical file");
  solve_c->add_option("--learning-log", a->learning_log,
                      "RL agents: write the learning curve (episode, mean views; "
                      "Kaba Fig. 6) as CSV here");
  solve_c->add_option("-o,--output", a->output, "Solution file (JSON)")->required();
  solve_c->add_flag("-q,--quiet", a->quiet, "No progress on stderr");

  return {{solve_c, [a] { return vp::cli::solve(*a); }}};
}

// vpbench verify
std::vector<Verb> add_verify(CLI::App& app) {
  auto a = std::make_shared<vp::cli::VerifyArgs>();
  auto* verify_c = app.add_subcommand("verify", "Recompute coverage and cost of a solution; exit 0 only if it holds");
  verify_c->add_option("instance", a->instance, "Instance file")->required();
  verify_c->add_option("solution", a->solution, "Solution file")->required();
  verify_c->add_option("--format", a->format, "auto, vpi, vpb, orlib, rail")->capture_default_str();
  verify_c->add_flag("-q,--quiet", a->quiet, "Only the exit status");

  return {{verify_c, [a] { return vp::cli::verify(*a); }}};
}

// vpbench render
std::vector<Verb> add_render(CLI::App& app) {
  auto a = std::make_shared<vp::cli::RenderArgs>();
  auto* render_c = app.add_subcommand("render",
                                      "Picture of a solution's coverage (faces coloured by their first covering "
                                      "view, uncovered grey, cameras drawn) as PNG, and optionally a coloured PLY");
  render_c->add_option("instance", a->instance, "Instance file with a mesh (from vpbench extract)")->required();
  render_c->add_option("solution", a->solution, "Solution file")->required();
  render_c->add_option("-o,--output", a->output, "Picture file: .png, or .jpg/.jpeg for JPEG")->required();
  render_c->add_option("--width", a->width, "Image width")->capture_default_str();
  render_c->add_option("--height", a->height, "Image height")->capture_default_str();
  render_c->add_option("--eye", a->eye, "Viewpoint px,py,pz,dx,dy,dz (default: automatic)");
  render_c
      ->add_option("--up", a->up,
                   "The scene's up axis for the automatic viewpoint: x|y|z|-x|-y|-z (default: the instance's, from "
                   "extract --up, else z)")
      ->check(CLI::IsMember({"x", "y", "z", "-x", "-y", "-z"}));
  render_c->add_flag("--overlap", a->overlap, "Green = seen by one chosen view, red = by several (Kaba Fig. 2)");
  render_c->add_flag("--no-cameras", a->no_cameras, "Do not draw the chosen cameras");
  render_c->add_flag("--no-caption", a->no_caption,
                     "No band under the picture (instance, solver, views, coverage, colour key; with --tour a scale "
                     "bar)");
  render_c->add_option("--tour", a->tour, "Draw the paths of this tour file (vpbench tour)");
  render_c->add_option("--ply", a->ply, "Also write the mesh with per-face colours and camera frusta as PLY");

  return {{render_c, [a] { return vp::cli::render(*a); }}};
}

// vpbench tour
std::vector<Verb> add_tour(CLI::App& app) {
  auto a = std::make_shared<vp::cli::TourArgs>();
  auto* tour_c = app.add_subcommand("tour",
                                    "Chain a solution's views into collision-free tours (OMPL) for one or K robots: "
                                    "path lengths, visit order, coverage versus distance");
  tour_c->add_option("instance", a->instance, "Instance file with mesh and poses (from vpbench extract)")->required();
  tour_c->add_option("solution", a->solution, "Solution file")->required();
  tour_c->add_option("-o,--output", a->output, "Tour file (JSON, vpbench-tour/1)")->required();
  tour_c
      ->add_option("--space", a->space, "aerial (R^3, clearance from the mesh) or ground (SE(2) on the projected map)")
      ->check(CLI::IsMember({"aerial", "ground"}))
      ->capture_default_str();
  tour_c->add_option("--robots", a->robots, "Number of robots")->check(CLI::Range(1, 1000))->capture_default_str();
  tour_c->add_option("--start", a->start, "auto (a take-off point outside the scene), x,y,z, or view:ID")
      ->capture_default_str();
  tour_c->add_flag("--closed", a->closed, "Return to the start (closed tours)");
  tour_c->add_flag("--reproducible", a->reproducible,
                   "Write planning_s as 0: the same command and seed give a byte-identical file");
  tour_c->add_option("--objective", a->objective, "K robots: minmax (the longest tour) or sum")
      ->check(CLI::IsMember({"minmax", "sum"}))
      ->capture_default_str();
  tour_c->add_option("--planner", a->planner, "OMPL planner: prmstar, prm (roadmap reused), rrtconnect, rrtstar")
      ->check(CLI::IsMember({"prmstar", "prm", "rrtconnect", "rrtstar"}))
      ->capture_default_str();
  tour_c->add_option("--safety-radius", a->safety_radius,
                     "Clearance / robot radius in scene units (default 1 % of the "
                     "mesh's bounding diagonal)");
  tour_c->add_option("--padding", a->padding, "Grow the planning box by this fraction of its diagonal")
      ->capture_default_str();
  tour_c->add_option("--samples", a->samples, "Roadmap samples per growth round")->capture_default_str();
  tour_c->add_option("--query-time", a->query_time, "Seconds per query (tree planners)")->capture_default_str();
  tour_c->add_option("--total-time", a->total_time, "Seconds for all planning; beyond it the command fails")
      ->capture_default_str();
  tour_c->add_option("--cell", a->cell, "Ground: map cell size (default diagonal / 256)");
  tour_c->add_option("--height-limit", a->height_limit,
                     "Ground: obstacles up to this height above the floor (default all)");
  tour_c->add_option("--step", a->step, "Ground: obstacles start this far above the floor (default 1 % of the height)");
  tour_c->add_option("--seed", a->seed, "Seed of OMPL's random numbers")->check(seed_check())->capture_default_str();
  tour_c->add_option("--format", a->format, "auto, vpi, vpb")->capture_default_str();
  tour_c->add_flag("-q,--quiet", a->quiet, "No progress on stderr");

  return {{tour_c, [a] { return vp::cli::tour(*a); }}};
}

// vpbench evaluate
std::vector<Verb> add_evaluate(CLI::App& app) {
  auto a = std::make_shared<vp::cli::EvaluateArgs>();
  auto* eval_c = app.add_subcommand("evaluate",
                                    "Coverage versus distance of a tour file: summary on stdout; with -o the "
                                    "curve (CSV), summary (JSON) and plot (PNG)");
  eval_c->add_option("tour", a->tour, "Tour file (vpbench tour)")->required();
  eval_c->add_option("-o,--output-dir", a->output_dir, "Folder for curve.csv, summary.json, curve.png");
  eval_c->add_option("--instance", a->instance, "Instance file (default: the one the tour names)");
  eval_c->add_option("--speed", a->speed, "Scene units per second")->capture_default_str();
  eval_c->add_option("--dwell", a->dwell, "Seconds spent at each view")->capture_default_str();
  eval_c->add_option("--budget", a->budget, "Travel budget per robot in metres: report the coverage within it");
  eval_c->add_option("--metres-per-unit", a->metres_per_unit, "Metres per scene unit")->capture_default_str();
  eval_c->add_flag("--no-plot", a->no_plot, "No PNG");

  return {{eval_c, [a] { return vp::cli::evaluate(*a); }}};
}

// vpbench explore, tune-utility, render-map
std::vector<Verb> add_explore(CLI::App& app) {
  auto a = std::make_shared<vp::cli::ExploreArgs>();
  auto add_explore_options = [&a](CLI::App* c, const std::string& robots_help) {
    c->add_option("source", a->source, "Point cloud: BAL file (.txt/.bal) or PLY; default the embedded city's facades");
    c->add_option("--scene", a->scene, "Embedded scene whose facades are sampled (default city)");
    c->add_option("--density", a->density, "Scene points per square unit of facade")->capture_default_str();
    c->add_option("--detail", a->detail, "Scene detail")->capture_default_str();
    c->add_option("--scene-seed", a->scene_seed, "Scene seed")->check(seed_check())->capture_default_str();
    c->add_option("--robots", a->robots, robots_help)->capture_default_str();
    c->add_option("--budget", a->budget, "Travel budget per robot, metres")->capture_default_str();
    c->add_option("--metres-per-unit", a->metres_per_unit, "Metres per scene unit (BAL gauges are arbitrary)")
        ->capture_default_str();
    c->add_option("--voxel", a->voxel, "Voxel side, metres (§V-B: 4)")->capture_default_str();
    c->add_option("--utility", a->utility, "A, B, C from a tune-utility file");
    c->add_option("--A", a->A, "Utility weight of the gain (eq. 9)");
    c->add_option("--B", a->B, "Utility weight per metre travelled (eq. 9)");
    c->add_option("--C", a->C, "Utility weight per radian turned (eq. 9)");
    c->add_option("--start", a->start, "Start x,y (scene units); default the free cell nearest the cloud's centre");
    c->add_option("--seed", a->seed, "Seed (random strategies, OMPL)")->check(seed_check())->capture_default_str();
    c->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  };
  auto* explore_c = app.add_subcommand("explore",
                                       "Online multi-robot exploration with the directional visual descriptor "
                                       "(Tamassia et al.) under a travel budget");
  add_explore_options(explore_c, "Robot count, or a list (1,2,3,5) for a sweep");
  explore_c
      ->add_option("--strategy", a->strategy,
                   "coordinated, uncoordinated, random, semi-random, offline (set cover "
                   "+ tour on candidate ground poses), or all")
      ->check(CLI::IsMember({"coordinated", "uncoordinated", "random", "semi-random", "offline", "all"}))
      ->capture_default_str();
  explore_c
      ->add_option("--coordination", a->coordination,
                   "Coordinated strategy: discount what other robots will see per voxel (as published) or per "
                   "(voxel, direction bin)")
      ->check(CLI::IsMember({"voxel", "bin"}))
      ->capture_default_str();
  explore_c
      ->add_option("-o,--output", a->output,
                   "Result file (one run) or folder (a sweep: several robot counts or strategies)")
      ->required();
  explore_c->add_flag("--no-plot", a->no_plot, "Sweeps: no PNG");
  auto* tune_c = app.add_subcommand("tune-utility",
                                    "Tune A, B, C of the utility (eq. 9) with NLopt Sbplx on one robot "
                                    "(the paper's tuning phase)");
  add_explore_options(tune_c, "Robot count: 1, as the tuning phase of Tamassia §V-B runs one robot");
  tune_c->add_option("--max-evals", a->max_evals, "Exploration runs NLopt may spend")->capture_default_str();
  tune_c->add_option("-o,--output", a->output, "Utility file (JSON)")->required();
  auto rm = std::make_shared<vp::cli::RenderMapArgs>();
  auto* rmap_c = app.add_subcommand("render-map",
                                    "Top-down map of exploration runs: obstacles, observed points, paths (Fig. 6/7)");
  rmap_c->add_option("runs", rm->runs, "Result files of vpbench explore (same scene)")->required();
  rmap_c->add_option("-o,--output", rm->output, "Picture file: .png, or .jpg/.jpeg for JPEG")->required();
  rmap_c->add_option("--width", rm->width, "Image width")->capture_default_str();

  return {{explore_c, [a] { return vp::cli::explore_cmd(*a); }},
          {tune_c, [a] { return vp::cli::tune_utility_cmd(*a); }},
          {rmap_c, [rm] { return vp::cli::render_map_cmd(*rm); }}};
}

// vpbench compare
std::vector<Verb> add_compare(CLI::App& app) {
  auto a = std::make_shared<vp::cli::CompareArgs>();
  auto* compare_c = app.add_subcommand(
      "compare",
      "Run a campaign (instances x solvers x rcc x seeds), each run isolated and verified, records appended "
      "to DIR/results.jsonl; re-running resumes. Or emit the runs as jobs for GNU parallel / Slurm");
  compare_c->add_option("campaign", a->campaign, "Campaign file (JSON, docs/formats.md)")->required();
  compare_c->add_option("-o,--output-dir", a->output_dir,
                        "Result folder (records, solutions, logs, instance cache); "
                        "default runs/<campaign name>");
  compare_c->add_option("--max-runs", a->max_runs, "Refuse a campaign that expands to more runs than this")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 40));
  compare_c->add_option("-j,--jobs", a->jobs, "Runs at once (1 gives the fairest timings)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  compare_c->add_option("--run", a->runs, "Execute only this run id (repeatable); records go to DIR/shards/ID.jsonl");
  compare_c->add_option("--emit-jobs", a->emit_jobs,
                        "Write one self-contained command per pending run to this file "
                        "(for GNU parallel), extract the instances, and stop");
  compare_c->add_option("--emit-slurm", a->emit_slurm, "Write a Slurm array script for the pending runs, and stop");
  compare_c->add_flag("--list", a->list, "Print the run ids and what they are, and stop");
  compare_c->add_flag("--reproducible", a->reproducible,
                      "Records and files without times, memory, host or dates (for runs bounded by iteration_limit: "
                      "byte-identical results for any -j)");
  compare_c->add_flag("-q,--quiet", a->quiet, "No progress on stderr");

  return {{compare_c, [a] { return vp::cli::compare(*a); }}};
}

// vpbench merge
std::vector<Verb> add_merge(CLI::App& app) {
  auto a = std::make_shared<vp::cli::MergeArgs>();
  auto* merge_c = app.add_subcommand("merge",
                                     "Combine result shards (files, or folders with results.jsonl / shards/) into one "
                                     "result set; duplicated runs and mixed vpbench versions are rejected");
  merge_c->add_option("inputs", a->inputs, "Result files or folders")->required();
  merge_c->add_option("-o,--output", a->output, "Merged .jsonl file")->required();

  return {{merge_c, [a] { return vp::cli::merge(*a); }}};
}

// vpbench suite build, suite reference
std::vector<Verb> add_suite(CLI::App& app) {
  auto* suite_c = app.add_subcommand("suite",
                                     "The view-planning instance suite: build its instances, derive its "
                                     "reference values");
  suite_c->require_subcommand(1);
  auto sb = std::make_shared<vp::cli::SuiteBuildArgs>();
  auto* suite_build_c = suite_c->add_subcommand(
      "build",
      "Extract every instance of a suite file (bench/suite/suite.json); refuse one whose fingerprint differs "
      "from the reference beside it");
  suite_build_c->add_option("suite", sb->suite, "Suite file (a campaign file: its instances are the suite)")
      ->required();
  suite_build_c->add_option("-o,--output-dir", sb->output_dir, "Folder for the instance files and suite.tsv")
      ->required();
  suite_build_c->add_option("--reference", sb->reference,
                            "Reference values to check against (default: REFERENCE.tsv "
                            "beside the suite file, when present)");
  auto sr = std::make_shared<vp::cli::SuiteReferenceArgs>();
  auto* suite_ref_c = suite_c->add_subcommand(
      "reference", "Reference values (best cover, best certified bound, per instance and rcc) from campaign results");
  suite_ref_c->add_option("results", sr->results, "Result folders or .jsonl files of `vpbench compare`")->required();
  suite_ref_c->add_option("-o,--output", sr->output, "REFERENCE.tsv to write")->required();
  suite_ref_c->add_option("--base", sr->base,
                          "An earlier REFERENCE.tsv whose rows stand unless a record gives a smaller cover or a "
                          "greater bound (the raw runs behind it need not be at hand)");

  return {{suite_build_c, [sb] { return vp::cli::suite_build(*sb); }},
          {suite_ref_c, [sr] { return vp::cli::suite_reference(*sr); }}};
}

// vpbench report
std::vector<Verb> add_report(CLI::App& app) {
  auto a = std::make_shared<vp::cli::ReportArgs>();
  auto* report_c = app.add_subcommand("report",
                                      "Tables (Markdown, CSV) in the papers' layout and plots (PNG, gnuplot) "
                                      "from a result folder");
  report_c->add_option("results", a->results, "Result folder of `vpbench compare` (or a .jsonl file)")->required();
  report_c->add_option("-o,--output-dir", a->output_dir, "Report folder")->required();
  report_c->add_option("--optima", a->optima,
                       "TSV of best-known values (columns instance, best_known), e.g. OR-Library OPTIMA.tsv");
  report_c->add_option("--reference", a->reference,
                       "Reference values of an instance suite (bench/suite/REFERENCE.tsv): gaps to certified bounds");
  report_c->add_flag("--no-plots", a->no_plots, "Tables only");
  report_c
      ->add_option("--format", a->format,
                   "Tables also as LaTeX booktabs (tex: report-tables.tex) or CSV files (csv: tables/); md: "
                   "report.md only")
      ->check(CLI::IsMember({"md", "tex", "csv"}))
      ->capture_default_str();
  report_c->add_flag("-q,--quiet", a->quiet, "No summary on stderr");

  return {{report_c, [a] { return vp::cli::report(*a); }}};
}

// vpbench export
std::vector<Verb> add_export(CLI::App& app) {
  auto a = std::make_shared<vp::cli::ExportArgs>();
  auto* export_c = app.add_subcommand(
      "export", "A result folder as an SQLite database: tables runs, traces and instances (docs/formats.md)");
  export_c->add_option("results", a->results, "Result folder of `vpbench compare` (or a .jsonl file)")->required();
  export_c->add_option("--sqlite", a->sqlite, "Database file to write (replaced if it exists)")->required();
  export_c->add_flag("-q,--quiet", a->quiet, "No summary on stderr");
  return {{export_c, [a] { return vp::cli::export_cmd(*a); }}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vpbench: model-based view planning as a verified set-cover benchmark.\n"
      "Data flow: mesh -> candidate views -> Embree visibility -> instance -> solver -> verified solution."};
  app.set_version_flag("--version", std::string(vp::cli::vpbench_version()) + " (" + vp::cli::vpbench_commit() + ")");
  app.require_subcommand(1);
  double memory_limit_mb = 0;
  app.add_option("--memory-limit", memory_limit_mb,
                 "MB: refuse instances and extractions estimated above this (default: available memory); "
                 "before or after the verb");
  app.fallthrough();  // verbs created below inherit it: a verb passes --memory-limit up to here
  app.footer(
      "Exit status: 0 ok, 1 check failed (e.g. verify), 2 bad input, 3 internal error.\n"
      "Formats and semantics: docs/formats.md, docs/cli.md.");
  std::vector<Verb> verbs;
  for (auto add :
       {add_demo, add_scene, add_extract, add_join, add_info, add_convert, add_solvers, add_solve, add_verify,
        add_render, add_tour, add_evaluate, add_explore, add_compare, add_merge, add_suite, add_report, add_export})
    for (auto& v : add(app)) verbs.push_back(std::move(v));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    if (rc != 0) suggest(app, argc, argv);
    return rc == 0 ? 0 : vp::kExitBadInput;
  }
  vp::set_memory_limit_mb(memory_limit_mb);
  try {
    for (const auto& v : verbs)
      if (*v.command) return v.run();
  } catch (const vp::InputError& e) {
    say_error("vpbench: error: ", e.what());
    return vp::kExitBadInput;
  } catch (const std::bad_alloc&) {
    say_error("vpbench: error: ", "out of memory");
    return vp::kExitInternal;
  } catch (const std::exception& e) {
    say_error("vpbench: internal error: ", e.what());
    return vp::kExitInternal;
  }
  return vp::kExitInternal;
}
