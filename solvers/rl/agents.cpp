// Reinforcement-learning lambda-agents (Kaba, Uzunbas & Lim 2017, §5.1, Alg. 2-3,
// §6): an agent learns which lambda of Lambda to use at each step of the
// lambda-greedy NBV (Alg. 1), with a sigmoid value network (eq. 5-6) and
// accumulating eligibility traces.
//   rl-watkins-q  Alg. 2: Q(s, lambda), epsilon-exploration during the first
//                 `explore_episodes` episodes, traces cut on exploratory actions
//   rl-sarsa      on-policy SARSA(mu) with the same conventions (no exploration
//                 by default, as in §6)
//   rl-td         Alg. 3: V(s), the successor of highest value is taken
// Reward -1 per step, no discount; an episode starts from a random single view
// and ends when the rcc target holds. As in Alg. 2-3 the terminal state itself
// is trained towards r = -1, so a state's value estimates -(views still to add + 1).
// Not in the paper, and a parameter (demo_episode, default on): episode 0 is a
// demonstration that starts at greedy's first view and takes the smallest
// lambda (0 = greedy) at every step, and is learned from like any other
// episode; so the best answer met during training is never worse than greedy.
// With train_rcc the agent trains at another coverage target than it plans
// at (Kaba Fig. 7 (ii)-(iii)).
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <random>
#include <unordered_set>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/json.hpp"
#include "core/names.hpp"
#include "solution/verify.hpp"
#include "solvers/coverage.hpp"
#include "solvers/rl/environment.hpp"
#include "solvers/rl/network.hpp"
#include "solvers/rl/rl.hpp"
#include "solvers/solvers.hpp"

namespace vp {
namespace rl {

namespace {
constexpr NameTable<AgentKind, 3> kAgentNames{
    {{AgentKind::Sarsa, "rl-sarsa"}, {AgentKind::WatkinsQ, "rl-watkins-q"}, {AgentKind::Td, "rl-td"}}};
}  // namespace

std::string to_string(AgentKind k) { return name_of(kAgentNames, k); }

Agent::Agent(AgentKind kind, Environment& env, const AgentConfig& cfg)
    : kind_(kind), env_(env), cfg_(cfg), n_(env.num_inputs()), actions_(env.num_actions()) {
  net_ = ValueNetwork(kind == AgentKind::Td ? n_ : n_ + actions_, cfg.hidden, cfg.seed);
}

double Agent::q(const Eigen::VectorXd& z, int a) const { return net_.value(z, n_ + a); }

int Agent::greedy_action(const Eigen::VectorXd& z) const {
  int best = 0;
  double bv = q(z, 0);
  for (int a = 1; a < actions_; ++a) {
    double v = q(z, a);
    if (v > bv) bv = v, best = a;
  }
  return best;
}

// TD: the action whose successor state the network values highest (Alg. 3,
// lines 13-14); -1 when no action adds a view.
int Agent::best_successor(const Eigen::VectorXd& z, double* value) {
  int best = -1;
  double bv = -1e300;
  for (int a = 0; a < actions_; ++a) {
    std::int32_t c = env_.peek(a);
    if (c < 0) continue;
    double v = net_.value(z, c);
    if (v > bv) bv = v, best = a;
  }
  if (value) *value = bv;
  return best;
}

std::size_t Agent::episode(std::int32_t start, double epsilon, std::mt19937_64& rng, int forced_action) {
  auto t0 = std::chrono::steady_clock::now();
  auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const double alpha = cfg_.alpha, mu = cfg_.trace;
  env_.reset(start);
  net_.clear_traces();
  Eigen::VectorXd z = net_.preactivation(env_.active());
  auto choose = [&](bool& explored) {
    explored = false;
    if (forced_action >= 0) {
      explored = kind_ == AgentKind::WatkinsQ && forced_action != greedy_action(z);
      return forced_action;
    }
    if (epsilon > 0 && uniform() < epsilon) {
      explored = true;
      return static_cast<int>(rng() % static_cast<std::uint64_t>(actions_));
    }
    return greedy_action(z);
  };
  std::size_t guard = 0;
  if (kind_ == AgentKind::Td) {
    for (;;) {
      net_.accumulate(z, env_.active(), -1);  // e <- e + grad v(s)
      double delta = -1.0 - net_.value(z);    // delta <- r - v(s)
      if (env_.terminal() || ++guard > static_cast<std::size_t>(n_)) {
        net_.apply(alpha * delta);
        break;
      }
      double v_next = 0;
      int a = forced_action >= 0 ? forced_action : best_successor(z, &v_next);
      if (a < 0 || env_.peek(a) < 0) {  // no view adds area: the target cannot be met
        net_.apply(alpha * delta);
        break;
      }
      env_.step(a);
      z = net_.preactivation(env_.active());
      delta += net_.value(z);  // delta <- delta + v(s')
      net_.apply(alpha * delta);
      net_.decay_traces(mu);
      z = net_.preactivation(env_.active());  // weights changed
    }
  } else {
    bool explored;
    int a = choose(explored);
    for (;;) {
      net_.accumulate(z, env_.active(), n_ + a);  // e <- e + grad q(s, a)
      double delta = -1.0 - q(z, a);
      if (env_.terminal() || ++guard > static_cast<std::size_t>(n_)) {
        net_.apply(alpha * delta);
        break;
      }
      if (env_.peek(a) < 0) {
        net_.apply(alpha * delta);
        break;
      }
      env_.step(a);
      z = net_.preactivation(env_.active());
      int next;
      if (kind_ == AgentKind::WatkinsQ) {
        delta += q(z, greedy_action(z));  // Alg. 2 line 20: max_a q(s', a)
        net_.apply(alpha * delta);
        z = net_.preactivation(env_.active());
        next = choose(explored);
        if (explored)
          net_.clear_traces();  // line 25: e <- 0
        else
          net_.decay_traces(mu);  // line 23: e <- mu e
      } else {                    // SARSA: q(s', a') of the action taken
        next = choose(explored);
        delta += q(z, next);
        net_.apply(alpha * delta);
        net_.decay_traces(mu);
        z = net_.preactivation(env_.active());
      }
      a = next;
    }
  }
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return env_.active().size();
}

double Agent::state_value(const std::vector<std::int32_t>& active) const {
  Eigen::VectorXd z = net_.preactivation(active);
  if (kind_ == AgentKind::Td) return net_.value(z);
  return q(z, greedy_action(z));
}

std::vector<std::int32_t> Agent::rollout(std::int32_t start, std::vector<std::pair<double, double>>* analysis) {
  env_.reset(start);
  std::vector<double> estimates;
  std::size_t guard = 0;
  while (true) {
    estimates.push_back(state_value(env_.active()));
    if (env_.terminal() || ++guard > static_cast<std::size_t>(n_)) break;
    Eigen::VectorXd z = net_.preactivation(env_.active());
    int a = kind_ == AgentKind::Td ? best_successor(z, nullptr) : greedy_action(z);
    if (a < 0 || env_.peek(a) < 0) break;
    env_.step(a);
  }
  if (analysis) {
    // Actual return of the k-th state: -(states from it to the end, itself included).
    const auto len = estimates.size();
    for (std::size_t k = 0; k < len; ++k) analysis->push_back({estimates[k], -static_cast<double>(len - k)});
  }
  return env_.active();
}

std::int32_t Agent::best_start(const std::function<bool()>& stop) const {
  std::int32_t best = 0;
  double bv = -1e300;
  for (std::int32_t c = 0; c < env_.num_starts(); ++c) {
    if (stop && (c & 255) == 255 && stop()) break;
    double v = state_value({c});
    if (v > bv) bv = v, best = c;
  }
  return best;
}

nlohmann::json Agent::save(const std::string& fingerprint, const std::vector<double>& lambdas) const {
  return {{"format", "vpbench-rl-model/1"},
          {"agent", to_string(kind_)},
          {"instance_fingerprint", fingerprint},
          {"lambdas", lambdas},
          {"episodes_trained", episodes_trained_},
          {"seed", cfg_.seed},
          {"network", net_.to_json()}};
}

void Agent::load(const nlohmann::json& j, const std::string& src, const std::string& fingerprint,
                 const std::vector<double>& lambdas) {
  auto bad = [&](const std::string& f, const std::string& why) { throw InputError(src, "field \"" + f + "\"", why); };
  if (!j.is_object() || j.value("format", "") != "vpbench-rl-model/1") bad("format", "expected \"vpbench-rl-model/1\"");
  if (j.value("agent", "") != to_string(kind_)) bad("agent", "model of another agent (" + j.value("agent", "?") + ")");
  if (j.value("instance_fingerprint", "") != fingerprint)
    bad("instance_fingerprint", "model trained on another instance");
  if (!j.contains("lambdas") || j["lambdas"] != nlohmann::json(lambdas)) bad("lambdas", "trained with another Lambda");
  if (!j.contains("episodes_trained") || !j["episodes_trained"].is_number_unsigned())
    bad("episodes_trained", "missing");
  ValueNetwork net = ValueNetwork::from_json(j["network"], src);
  if (net.inputs() != net_.inputs()) bad("network", "input size does not match the instance");
  net_ = std::move(net);
  episodes_trained_ = j["episodes_trained"].get<std::int64_t>();
}

}  // namespace rl

namespace {

using rl::AgentKind;

std::uint64_t episode_seed(std::uint64_t seed, std::int64_t episode) {
  std::uint64_t x = seed * 0x9e3779b97f4a7c15ULL + static_cast<std::uint64_t>(episode) + 1;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Greedy's first view (most area per cost), where the demonstration episode starts.
std::int32_t greedy_first_view(const Instance& inst) {
  std::int32_t first = 0;
  double best_ratio = -1;
  for (std::size_t j = 0; j < inst.num_views(); ++j) {
    double a = 0;
    for (FaceId f : inst.faces_of(ViewId(static_cast<std::int32_t>(j)))) a += inst.face_weight[f.index()];
    if (a / inst.view_cost[j] > best_ratio) {
      best_ratio = a / inst.view_cost[j];
      first = static_cast<std::int32_t>(j);
    }
  }
  return first;
}

// The action of the smallest lambda (0 = greedy): the demonstration's every step.
int smallest_lambda(const std::vector<double>& lambdas) {
  int smallest = 0;
  for (int a = 1; a < static_cast<int>(lambdas.size()); ++a)
    if (lambdas[a] < lambdas[smallest]) smallest = a;
  return smallest;
}

// The views an episode may start from: those that see something.
std::vector<std::int32_t> start_views(const Instance& inst) {
  std::vector<std::int32_t> starts;
  for (std::size_t j = 0; j < inst.num_views(); ++j)
    if (!inst.faces_of(ViewId(static_cast<std::int32_t>(j))).empty()) starts.push_back(static_cast<std::int32_t>(j));
  return starts;
}

// The best answer met during training: every new episode's views, pruned.
// Episodes repeat (the MDP is deterministic and policies settle), and a
// repeated sequence prunes to the same answer, so each distinct sequence
// (its 64-bit FNV-1a hash, core/io.hpp) is pruned once.
class TrainingBest {
 public:
  TrainingBest(const Problem& p, bool prune) : p_(p), prune_(prune), state_(p.inst) {}

  // The sequence's views without the redundant ones, and whether they meet the target.
  std::pair<std::vector<ViewId>, bool> pruned(const std::vector<std::int32_t>& seq) {
    state_.clear();
    for (auto v : seq) state_.select(ViewId(v));
    if (prune_) remove_redundant(state_, p_.required);
    return {state_.order(), state_.covered() >= p_.required};
  }

  // Offers an episode's views, met at time_s; true when they are the best
  // answer so far.
  bool offer(const std::vector<std::int32_t>& seq, double time_s) {
    Fnv1a h;
    h.bytes(seq.data(), seq.size() * sizeof(seq[0]));
    if (!seen_.insert(h.digest()).second) return false;
    const auto [sel, ok] = pruned(seq);
    double cost = 0;
    for (ViewId v : sel) cost += p_.inst.view_cost[v.index()];
    if (!ok || cost >= cost_) return false;
    cost_ = cost;
    best_ = sel;
    time_s_ = time_s;
    return true;
  }

  const std::vector<ViewId>& best() const { return best_; }
  double cost() const { return cost_; }
  double time_s() const { return time_s_; }

 private:
  const Problem& p_;
  const bool prune_;
  CoverState state_;
  std::unordered_set<std::uint64_t> seen_;
  std::vector<ViewId> best_;
  double cost_ = std::numeric_limits<double>::infinity();
  double time_s_ = 0;
};

// Kaba Fig. 6 as data: the mean views per episode over blocks of
// episodes (200 blocks over the run), and a moving average for progress.
class LearningCurve {
 public:
  explicit LearningCurve(std::int64_t episodes) : block_(std::max<std::int64_t>(1, episodes / 200)) {}
  void add(std::int64_t episode, std::size_t views, std::int64_t done) {
    sum_ += static_cast<double>(views);
    moving_ = done == 1 ? static_cast<double>(views) : 0.99 * moving_ + 0.01 * static_cast<double>(views);
    if (++n_ == block_) close(episode + 1);
  }
  void close(std::int64_t episode) {
    if (n_ == 0) return;
    points_.push_back({episode, sum_ / static_cast<double>(n_)});
    sum_ = 0;
    n_ = 0;
  }
  double moving() const { return moving_; }
  const nlohmann::json& points() const { return points_; }

 private:
  const std::int64_t block_;
  double sum_ = 0, moving_ = 0;
  std::int64_t n_ = 0;
  nlohmann::json points_ = nlohmann::json::array();
};

// Training stops early enough for planning to fit in the time limit:
// planning costs about one episode plus one state value per initial view,
// timed here on up to 64 of them.
double planning_reserve(rl::Agent& agent, const std::vector<std::int32_t>& starts, const Termination& term) {
  const double probe_start = term.elapsed();
  const int probes = static_cast<int>(std::min<std::size_t>(64, starts.size()));
  for (int k = 0; k < probes; ++k) (void)agent.state_value({starts[k]});
  return 1.5 * (term.elapsed() - probe_start) / probes * static_cast<double>(starts.size()) + 0.02;
}

// Kaba Fig. 8: each initial view's estimated against its actual return.
nlohmann::json value_analysis(rl::Agent& agent, const std::vector<std::int32_t>& starts) {
  nlohmann::json pts = nlohmann::json::array();
  for (auto c : starts) {
    std::vector<std::pair<double, double>> a;
    agent.rollout(c, &a);
    for (std::size_t k = 0; k < a.size(); ++k) pts.push_back({a[k].first, a[k].second, k == 0 ? c : -1});
  }
  return {{"columns", {"estimated_return", "actual_return", "initial_view_or_-1"}}, {"points", pts}};
}

class RlSolver final : public Solver {
 public:
  explicit RlSolver(AgentKind k) : kind_(k) {}
  SolverResult solve(const Problem& p, const ParamSet& params, const Termination& term, Progress& progress) override {
    const Instance& inst = p.inst;
    SolverResult r;
    const std::vector<double> lambdas = params.get_list("lambdas");
    rl::AgentConfig cfg;
    cfg.hidden = static_cast<int>(params.get_int("hidden"));
    cfg.alpha = params.get_real("alpha");
    cfg.trace = params.get_real("trace");
    cfg.seed = p.seed;
    const double train_rcc = params.get_real("train_rcc");
    rl::ViewPlanningEnv env(inst, lambdas,
                            train_rcc > 0 ? required_weight(inst.coverable_weight(), train_rcc) : p.required, p.seed);
    env.set_overlap_at_zero(nbv0_is_paper(params));
    rl::Agent agent(kind_, env, cfg);
    if (const std::string& in = params.get_string("load_model"); !in.empty())
      agent.load(parse_json(read_file(in), in), in, inst.fingerprint(), lambdas);
    const std::vector<std::int32_t> starts = start_views(inst);
    if (starts.empty()) return infeasible(std::move(r));
    TrainingBest best(p, params.get_bool("prune"));
    LearningCurve curve(params.get_int("episodes"));
    const std::int64_t done = train(p, params, term, progress, env, agent, starts, best, curve);
    env.set_required(p.required);

    // Planning (§5.1): act greedily on the learned values from the initial
    // view the network values highest; it gets what is left, and at least
    // the start evaluation done so far.
    const std::int32_t start = agent.best_start([&] { return term.timed_out(); });
    const std::vector<std::int32_t> plan_seq = agent.rollout(start, nullptr);
    const auto [plan, plan_ok] = best.pruned(plan_seq);
    if (params.get_bool("value_analysis")) r.extra["value_analysis"] = value_analysis(agent, starts);
    if (const std::string& out_path = params.get_string("save_model"); !out_path.empty()) {
      const std::string text = agent.save(inst.fingerprint(), lambdas).dump() + "\n";
      write_file_atomic(out_path, [&](std::ostream& out) { out << text; });
    }
    r.extra["learning_curve"] = {{"columns", {"episode", "mean_views"}}, {"points", curve.points()}};
    if (!best.best().empty())
      r.alternatives.push_back({.name = "best_during_training", .selected = best.best(), .time_s = best.time_s()});
    r.extra["training"] = {{"episodes", done},
                           {"episodes_total", agent.episodes_trained()},
                           {"nbv_cache_states", env.cache_size()},
                           {"nbv_cache_misses", env.misses()},
                           {"plan_initial_view", start},
                           {"plan_length", plan_seq.size()}};
    r.extra["timing"] = {{"training_s", agent.seconds()},
                         {"seconds_per_episode", done ? agent.seconds() / static_cast<double>(done) : 0.0},
                         {"nbv_s", env.nbv_seconds()}};
    if (!plan_ok) return infeasible(std::move(r));
    r.selected = plan;
    double plan_cost = 0;
    for (ViewId v : plan) plan_cost += inst.view_cost[v.index()];
    progress.improved(plan_cost, "policy plan");
    r.status = done < params.get_int("episodes") ? SolveStatus::TimeLimit : SolveStatus::Feasible;
    return r;
  }

 private:
  // The training episodes (Alg. 2-3), episode 0 the greedy demonstration;
  // returns how many ran.
  std::int64_t train(const Problem& p, const ParamSet& params, const Termination& term, Progress& progress,
                     rl::ViewPlanningEnv& env, rl::Agent& agent, const std::vector<std::int32_t>& starts,
                     TrainingBest& best, LearningCurve& curve) const {
    const double epsilon = params.get_real("epsilon");
    const std::int64_t episodes = params.get_int("episodes");
    std::int64_t explore = params.get_int("explore_episodes");
    if (explore < 0) explore = episodes / 2;
    const std::int32_t greedy_first = greedy_first_view(p.inst);
    const int smallest = smallest_lambda(params.get_list("lambdas"));
    const std::int64_t first = agent.episodes_trained();
    const bool tty = p.verbose && ::isatty(2);
    auto last_print = std::chrono::steady_clock::now();
    double slowest_episode = 0;
    const double plan_reserve = planning_reserve(agent, starts, term);
    std::int64_t done = 0;
    for (std::int64_t e = first; e < first + episodes; ++e) {
      if (term.stop() || term.iteration_exhausted(done)) break;  // an iteration is an episode
      if (term.remaining() < 2 * slowest_episode + plan_reserve) break;
      const double episode_start = term.elapsed();
      std::mt19937_64 rng(episode_seed(p.seed, e));
      const bool demo = e == 0 && params.get_bool("demo_episode");
      const std::int32_t start = demo ? greedy_first : starts[rng() % starts.size()];
      const double eps = kind_ == AgentKind::WatkinsQ ? (e < explore ? epsilon : 0.0) : epsilon;
      const std::size_t views = agent.episode(start, eps, rng, demo ? smallest : -1);
      agent.count_episode();
      ++done;
      slowest_episode = std::max(slowest_episode, term.elapsed() - episode_start);
      // The trace follows the answer, the policy's plan; the training best
      // is an alternative answer with its own time.
      if (best.offer(env.active(), term.elapsed()))
        progress.note(fmt::format("best in training {} (episode {})", best.cost(), e));
      curve.add(e, views, done);
      if (tty && std::chrono::steady_clock::now() - last_print > std::chrono::seconds(2)) {
        last_print = std::chrono::steady_clock::now();
        fmt::print(stderr, "\r{}: episode {}/{}  {:.0f} episodes/s  moving average {:.2f} views  best {}   ",
                   to_string(kind_), e + 1, first + episodes, done / std::max(term.elapsed(), 1e-9), curve.moving(),
                   best.cost());
      } else if (!tty) {
        // A log (not a terminal) gets the framework's heartbeat line instead.
        progress.heartbeat(
            fmt::format("episode {}/{}, moving average {:.2f} views", e + 1, first + episodes, curve.moving()));
      }
    }
    if (tty) fmt::print(stderr, "\n");
    curve.close(first + done);
    return done;
  }

  AgentKind kind_;
};

SolverInfo rl_info(AgentKind k) {
  std::string eps = k == AgentKind::WatkinsQ ? "0.1" : "0";
  std::vector<ParamSpec> ps = {
      {"episodes", ParamType::Int, "100000", 0, 1e9, "learning episodes (Kaba §6: 100K); 0 = plan with a loaded model"},
      {"hidden", ParamType::Int, "200", 1, 10000, "sigmoid units in the hidden layer (§6: 200)"},
      {"alpha", ParamType::Real, "0.01", 1e-9, 10, "learning rate (§6: 0.01)"},
      {"trace", ParamType::Real, "0.5", 0, 1, "eligibility factor mu_e (§6: 0.5)"},
      {"epsilon", ParamType::Real, eps, 0, 1,
       k == AgentKind::WatkinsQ ? "exploration probability during the exploration episodes"
                                : "exploration probability (§6: none for SARSA and TD)"},
      {"explore_episodes", ParamType::Int, "-1", -1, 1e9,
       "episodes with exploration, counted from the first episode ever trained (-1 = half of `episodes`, §6)"},
      {"lambdas", ParamType::RealList, "0,1", 0, 10, "the action set Lambda (§6: {0, 1})"},
      {"prune", ParamType::Bool, "true", 0, 1, "remove redundant views from the answers"},
      {"value_analysis", ParamType::Bool, "false", 0, 1,
       "record estimated vs actual returns from every initial view (Fig. 8)"},
      {"demo_episode", ParamType::Bool, "true", 0, 1,
       "episode 0 follows greedy (lambda 0 from greedy's first view) and is learned from; not in the paper "
       "(false = the paper's training)"},
      {"train_rcc", ParamType::Real, "0", 0, 1,
       "train at this rcc, plan at the run's (0 = the run's rcc, as in §6; Fig. 7 (ii)-(iii))"},
      nbv0_param(),
      {"load_model", ParamType::String, "", 0, 0,
       "start from these trained weights (a file save_model wrote for this instance; resumes training)",
       FileRole::Input},
      {"save_model", ParamType::String, "", 0, 0, "save the trained weights to this file (docs/formats.md)",
       FileRole::Output},
  };
  const char* cite = k == AgentKind::WatkinsQ ? "Kaba et al. 2017, Alg. 2 (Watkins-Q)"
                     : k == AgentKind::Td     ? "Kaba et al. 2017, Alg. 3 (TD)"
                                              : "Kaba et al. 2017, §5.1 (SARSA); Sutton & Barto, SARSA(lambda)";
  return {rl::to_string(k),
          "RL lambda-agent: learns which lambda to use at each NBV step (value network with sigmoid hidden layer, "
          "eligibility traces); answer = the greedy policy's plan, plus best_during_training",
          cite,
          ps,
          {.anytime = true, .stochastic = true, .learns = true}};
}

}  // namespace

SolverEntry rl_sarsa_entry() {
  return {rl_info(AgentKind::Sarsa), [] { return std::make_unique<RlSolver>(AgentKind::Sarsa); }};
}
SolverEntry rl_watkins_q_entry() {
  return {rl_info(AgentKind::WatkinsQ), [] { return std::make_unique<RlSolver>(AgentKind::WatkinsQ); }};
}
SolverEntry rl_td_entry() {
  return {rl_info(AgentKind::Td), [] { return std::make_unique<RlSolver>(AgentKind::Td); }};
}

}  // namespace vp
