// The learning agents behind rl-sarsa, rl-watkins-q and rl-td (agents.cpp).
#pragma once
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solvers/rl/environment.hpp"
#include "solvers/rl/network.hpp"

namespace vp::rl {

enum class AgentKind { Sarsa, WatkinsQ, Td };
std::string to_string(AgentKind k);

struct AgentConfig {
  int hidden = 200;
  double alpha = 0.01;
  double trace = 0.5;
  std::uint64_t seed = 1;
};

class Agent {
 public:
  Agent(AgentKind kind, Environment& env, const AgentConfig& cfg);
  // One learning episode from `start`; forced_action >= 0 takes that action at
  // every step (the demonstration). Returns the number of inputs chosen.
  std::size_t episode(std::int32_t start, double epsilon, std::mt19937_64& rng, int forced_action = -1);
  // The greedy policy from `start`; with `analysis`, (estimated, actual) returns of each state.
  std::vector<std::int32_t> rollout(std::int32_t start, std::vector<std::pair<double, double>>* analysis);
  // The initial view whose state the network values highest; stops early
  // (best so far) when `stop` says so, so planning fits a time limit.
  std::int32_t best_start(const std::function<bool()>& stop = {}) const;
  double state_value(const std::vector<std::int32_t>& active) const;

  nlohmann::json save(const std::string& fingerprint, const std::vector<double>& lambdas) const;
  void load(const nlohmann::json& j, const std::string& source, const std::string& fingerprint,
            const std::vector<double>& lambdas);
  const ValueNetwork& network() const { return net_; }
  std::int64_t episodes_trained() const { return episodes_trained_; }
  void count_episode() { ++episodes_trained_; }
  double seconds() const { return seconds_; }

 private:
  double q(const Eigen::VectorXd& z, int a) const;
  int greedy_action(const Eigen::VectorXd& z) const;
  int best_successor(const Eigen::VectorXd& z, double* value);

  AgentKind kind_;
  Environment& env_;
  AgentConfig cfg_;
  int n_, actions_;
  ValueNetwork net_;
  std::int64_t episodes_trained_ = 0;
  double seconds_ = 0;
};

}  // namespace vp::rl
