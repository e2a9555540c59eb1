#include <gtest/gtest.h>
#include <sys/wait.h>

#include <sstream>

#include <functional>
#include <random>

#include "core/error.hpp"
#include "instance/formats.hpp"
#include "solution/verify.hpp"
#include "solvers/boundary.hpp"
#include "solvers/rl/rl.hpp"
#include "solvers/solvers.hpp"
#include "test_util.hpp"

namespace vp {
namespace {

using rl::ValueNetwork;

TEST(ValueNetwork, GradientsEqualFiniteDifferences) {
  ValueNetwork net(7, 5, 3);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(7);
  x[1] = x[4] = x[6] = 1;
  Eigen::VectorXd g = net.gradient_dense(x), theta = net.parameters();
  for (Eigen::Index k = 0; k < theta.size(); ++k) {
    const double h = 1e-6;
    Eigen::VectorXd tp = theta, tm = theta;
    tp[k] += h;
    tm[k] -= h;
    ValueNetwork a = net, b = net;
    a.set_parameters(tp);
    b.set_parameters(tm);
    double fd = (a.value_dense(x) - b.value_dense(x)) / (2 * h);
    EXPECT_NEAR(g[k], fd, 1e-7) << "parameter " << k;
  }
}

TEST(ValueNetwork, SparseIncrementalPassEqualsDenseForwardPass) {
  ValueNetwork net(50, 20, 9);
  std::vector<std::int32_t> active = {3, 17, 41};
  Eigen::VectorXd x = Eigen::VectorXd::Zero(50);
  for (auto j : active) x[j] = 1;
  Eigen::VectorXd z = net.preactivation(active);
  EXPECT_NEAR(net.value(z), net.value_dense(x), 1e-12);
  // Adding one input is one column added to the pre-activation.
  x[8] = 1;
  EXPECT_NEAR(net.value(z, 8), net.value_dense(x), 1e-12);
  // The traces hold exactly the dense gradient.
  net.clear_traces();
  net.accumulate(z, active, 8);
  ValueNetwork stepped = net;
  stepped.apply(1.0);
  Eigen::VectorXd expect = net.parameters() + net.gradient_dense(x);
  EXPECT_LT((stepped.parameters() - expect).cwiseAbs().maxCoeff(), 1e-12);
}

// A chain of K + 1 states: every action adds the next input; the last state is
// terminal. With reward -1 per step and the terminal state trained towards -1,
// v(k) = q(k, a) = -(K - k + 1).
class ChainEnv final : public rl::Environment {
 public:
  explicit ChainEnv(int k) : k_(k) {}
  int num_inputs() const override { return k_ + 1; }
  int num_actions() const override { return 2; }
  int num_starts() const override { return 1; }
  void reset(std::int32_t) override { active_.assign(1, 0); }
  bool terminal() override { return static_cast<int>(active_.size()) == k_ + 1; }
  const std::vector<std::int32_t>& active() const override { return active_; }
  std::int32_t peek(int) override { return terminal() ? -1 : static_cast<std::int32_t>(active_.size()); }
  void step(int a) override {
    if (peek(a) >= 0) active_.push_back(peek(a));
  }

 private:
  int k_;
  std::vector<std::int32_t> active_;
};

TEST(RlAgents, TracesLearnTheExactValuesOfAChain) {
  const int K = 5;
  for (auto kind : {rl::AgentKind::Td, rl::AgentKind::Sarsa, rl::AgentKind::WatkinsQ}) {
    ChainEnv env(K);
    rl::AgentConfig cfg;
    cfg.hidden = 16;
    cfg.alpha = 0.05;
    cfg.trace = 0.5;
    rl::Agent agent(kind, env, cfg);
    std::mt19937_64 rng(1);
    for (int e = 0; e < 4000; ++e) EXPECT_EQ(agent.episode(0, 0.0, rng), static_cast<std::size_t>(K + 1));
    std::vector<std::int32_t> state = {0};
    for (int k = 0; k <= K; ++k) {
      EXPECT_NEAR(agent.state_value(state), -(K - k + 1.0), 0.15) << rl::to_string(kind) << " state " << k;
      state.push_back(k + 1);
    }
  }
}

Instance shipped_instance(const char* name) {
  return read_instance(std::string(VPBENCH_SOURCE_DIR) + "/instances/" + name);
}

Solution run_on(const Instance& inst, const std::string& solver, std::vector<std::string> params, double rcc = 1.0,
                std::uint64_t seed = 1, std::string load = "", std::string save = "") {
  RunOptions o;
  o.solver = solver;
  o.rcc = rcc;
  o.time_limit = 120;
  o.params = std::move(params);
  o.seed = seed;
  if (!load.empty()) o.params.push_back("load_model=" + load);
  if (!save.empty()) o.params.push_back("save_model=" + save);
  return run_solver(inst, "test", o);
}

// Exhaustive search over Lambda^depth from every initial view: the fewest views
// any lambda-sequence of Kaba's MDP reaches.
std::size_t best_sequence_length(const Instance& inst, const std::vector<double>& lambdas, double rcc) {
  const double required = rcc * inst.coverable_weight() * (1 - kCoverageTolerance);
  std::size_t best = SIZE_MAX;
  std::function<void(BoundaryCover&, std::size_t)> dfs = [&](BoundaryCover& bc, std::size_t depth) {
    if (bc.meets(required)) {
      best = std::min(best, depth);
      return;
    }
    if (depth + 1 >= best) return;
    for (double l : lambdas) {
      BoundaryCover next = bc;
      ViewId v = next.nbv(l);
      if (v.value() < 0) continue;
      next.select(v);
      dfs(next, depth + 1);
    }
  };
  for (std::size_t j = 0; j < inst.num_views(); ++j) {
    BoundaryCover bc(inst);
    bc.select(ViewId(static_cast<std::int32_t>(j)));
    dfs(bc, 1);
  }
  return best;
}

// The agent's best in training: the one alternative answer of its solution.
const AlternativeAnswer& training_best(const Solution& s) {
  static const AlternativeAnswer none{};
  EXPECT_EQ(s.alternatives.size(), 1u) << s.solver;
  if (s.alternatives.empty()) return none;
  EXPECT_EQ(s.alternatives[0].name, "best_during_training");
  return s.alternatives[0];
}

// The answer's trace is the plan's: its last point is the plan's objective,
// found when planning ended, and the best in training carries its own time.
TEST(RlAgents, TraceFollowsThePlanAndTheTrainingBestHasItsTime) {
  Instance inst = shipped_instance("knot-small-sphere40.vpi");
  for (const char* agent : {"rl-sarsa", "rl-watkins-q", "rl-td"}) {
    Solution s = run_on(inst, agent, {"episodes=300"});
    ASSERT_TRUE(verify(inst, s).ok) << agent;
    ASSERT_FALSE(s.trace.empty()) << agent;
    EXPECT_DOUBLE_EQ(s.trace.back().objective, s.objective) << agent;
    for (const TracePoint& tp : s.trace) EXPECT_GE(tp.objective, s.objective - 1e-9) << agent;
    const AlternativeAnswer& b = training_best(s);
    EXPECT_GT(b.time_s, 0) << agent;
    EXPECT_LE(b.time_s, s.time_s) << agent;
    // A claim the verifier rejects makes the file invalid.
    Solution forged = s;
    forged.alternatives[0].objective -= 1;
    EXPECT_FALSE(verify(inst, forged).ok) << agent;
  }
}

TEST(RlAgents, PlansReachTheBestLambdaSequenceAndNeverLoseToGreedy) {
  Instance inst = shipped_instance("cube-sphere12.vpi");
  std::size_t best = best_sequence_length(inst, {0, 1}, 1.0);
  Solution greedy = run_on(inst, "greedy", {});
  for (const char* agent : {"rl-sarsa", "rl-watkins-q", "rl-td"}) {
    Solution s = run_on(inst, agent, {"episodes=3000"});
    ASSERT_TRUE(verify(inst, s).ok) << agent;
    EXPECT_EQ(s.extra["training"]["plan_length"].get<std::size_t>(), best) << agent;
    const AlternativeAnswer& b = training_best(s);
    EXPECT_LE(b.objective, greedy.objective) << agent;
    EXPECT_EQ(s.extra["learning_curve"]["points"].size(), 200u) << agent;
  }
}

TEST(RlAgents, BestDuringTrainingNeverWorseThanGreedyOnTheKnot) {
  Instance inst = shipped_instance("knot-small-sphere40.vpi");
  for (double rcc : {1.0, 0.99}) {
    Solution greedy = run_on(inst, "greedy", {}, rcc);
    for (const char* agent : {"rl-sarsa", "rl-watkins-q", "rl-td"}) {
      Solution s = run_on(inst, agent, {"episodes=500"}, rcc);
      EXPECT_TRUE(verify(inst, s).ok) << agent;
      EXPECT_LE(training_best(s).objective, greedy.objective) << agent << " rcc " << rcc;
    }
  }
}

// The fidelity switches: demo_episode (episode 0 follows greedy) and
// train_rcc (train at one rcc, plan at another).
TEST(RlAgents, DemonstrationAndTrainingTargetAreParameters) {
  Instance inst = shipped_instance("knot-small-sphere40.vpi");
  Solution unpruned = run_on(inst, "lambda-greedy", {"lambda=0", "prune=false"});
  for (const char* agent : {"rl-sarsa", "rl-td"}) {
    // One episode, one learning-curve point per episode: with the
    // demonstration, episode 0 takes greedy's views.
    Solution demo = run_on(inst, agent, {"episodes=1"});
    ASSERT_EQ(demo.extra["learning_curve"]["points"].size(), 1u) << agent;
    EXPECT_EQ(demo.extra["learning_curve"]["points"][0][1].get<double>(), static_cast<double>(unpruned.selected.size()))
        << agent;
    // Without it, episode 0 starts from a random view like the others: over
    // a few seeds some answer differs from the demonstration's.
    bool other_answer = false;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      Solution s = run_on(inst, agent, {"episodes=1", "demo_episode=false"}, 1.0, seed);
      ASSERT_TRUE(verify(inst, s).ok) << agent;
      other_answer |= training_best(s).selected != training_best(demo).selected;
    }
    EXPECT_TRUE(other_answer) << agent;
    // train_rcc equal to the run's rcc is the default; trained at 1.0, the
    // plan is made and verified at 0.9.
    Solution same = run_on(inst, agent, {"episodes=200", "train_rcc=0.9"}, 0.9);
    Solution dflt = run_on(inst, agent, {"episodes=200"}, 0.9);
    EXPECT_EQ(same.selected, dflt.selected) << agent;
    EXPECT_EQ(same.extra["learning_curve"], dflt.extra["learning_curve"]) << agent;
    Solution cross = run_on(inst, agent, {"episodes=200", "train_rcc=1"}, 0.9);
    EXPECT_TRUE(verify(inst, cross).ok) << agent;
    EXPECT_EQ(cross.params["train_rcc"], 1.0) << agent;
    EXPECT_NE(cross.extra["learning_curve"], dflt.extra["learning_curve"]) << agent;
  }
}

TEST(RlAgents, SameSeedSameWeightsAndPlanAndSaveLoadReplans) {
  Instance inst = shipped_instance("knot-small-sphere40.vpi");
  auto dir = test::temp_dir();
  for (const char* agent : {"rl-sarsa", "rl-watkins-q", "rl-td"}) {
    std::string m1 = (dir / (std::string(agent) + "-1.json")).string(),
                m2 = (dir / (std::string(agent) + "-2.json")).string();
    Solution a = run_on(inst, agent, {"episodes=300", "explore_episodes=100"}, 1.0, 7, "", m1);
    Solution b = run_on(inst, agent, {"episodes=300", "explore_episodes=100"}, 1.0, 7, "", m2);
    EXPECT_EQ(a.selected, b.selected) << agent;
    EXPECT_EQ(test::read_text(m1), test::read_text(m2)) << agent << ": weights differ";
    // Planning from the saved model without training gives the same plan.
    Solution c = run_on(inst, agent, {"episodes=0"}, 1.0, 7, m1, "");
    EXPECT_EQ(c.selected, a.selected) << agent;
    // Resuming: 300 + 300 episodes from the model equal 600 at once.
    std::string m3 = (dir / (std::string(agent) + "-3.json")).string(),
                m4 = (dir / (std::string(agent) + "-4.json")).string();
    // (explore_episodes counts from the first episode ever trained.)
    run_on(inst, agent, {"episodes=300", "explore_episodes=100"}, 1.0, 7, m1, m3);
    run_on(inst, agent, {"episodes=600", "explore_episodes=100"}, 1.0, 7, "", m4);
    EXPECT_EQ(test::read_text(m3), test::read_text(m4)) << agent << ": resumed training differs";
  }
  // A model for another instance or agent is refused.
  Instance other = shipped_instance("cube-sphere12.vpi");
  std::string m = (dir / "rl-td-1.json").string();
  EXPECT_THROW(run_on(other, "rl-td", {"episodes=0"}, 1.0, 7, m, ""), InputError);
  EXPECT_THROW(run_on(inst, "rl-sarsa", {"episodes=0"}, 1.0, 7, m, ""), InputError);
}

}  // namespace
}  // namespace vp

namespace vp {
namespace {

// Kaba Fig. 6 as a typed log: `solve --learning-log` writes episode, mean views.
TEST(Rl, LearningLogIsATypedCsv) {
  auto d = test::temp_dir();
  std::string bin = VPBENCH_BINARY, inst = std::string(VPBENCH_SOURCE_DIR) + "/instances/knot-small-sphere40.vpi";
  std::string log = (d / "curve.csv").string(), sol = (d / "s.json").string();
  ASSERT_EQ(std::system((bin + " solve " + inst + " --solver rl-sarsa --param episodes=500 -q -o " + sol +
                         " --learning-log " + log)
                            .c_str()),
            0);
  std::istringstream in(test::read_text(log));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "episode,mean_views");
  int rows = 0;
  double last_episode = 0;
  while (std::getline(in, line)) {
    double ep = 0, views = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf", &ep, &views), 2) << line;
    EXPECT_GT(ep, last_episode);
    EXPECT_GT(views, 0);
    last_episode = ep;
    ++rows;
  }
  EXPECT_GT(rows, 5);
  EXPECT_LE(last_episode, 500);
  // Not an RL agent: refused before solving, nothing written.
  std::string sol2 = (d / "g.json").string();
  int st = std::system((bin + " solve " + inst + " --solver greedy -q -o " + sol2 + " --learning-log " +
                        (d / "x.csv").string() + " 2>/dev/null")
                           .c_str());
  EXPECT_EQ(WEXITSTATUS(st), 2);
  EXPECT_FALSE(std::filesystem::exists(sol2));
}

}  // namespace
}  // namespace vp
