// The episodic, deterministic MDP the agents learn on (Kaba §5.1): a state is a
// set of chosen inputs (views), an action an index into Lambda, a transition
// adds one input, reward -1 per step, no discount. The view-planning MDP
// (ViewPlanningEnv) and the small chain MDP of the tests both implement it.
#pragma once
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "instance/instance.hpp"
#include "solvers/boundary.hpp"

namespace vp::rl {

class Environment {
 public:
  virtual ~Environment() = default;
  virtual int num_inputs() const = 0;
  virtual int num_actions() const = 0;
  virtual int num_starts() const = 0;  // start states are single inputs 0..num_starts-1
  virtual void reset(std::int32_t start) = 0;
  virtual bool terminal() = 0;
  virtual const std::vector<std::int32_t>& active() const = 0;  // chosen inputs, in order
  // The input step(a) would add (-1 if none can be added); no state change.
  virtual std::int32_t peek(int action) = 0;
  virtual void step(int action) = 0;
};

// Kaba's MDP on an instance: a transition adds NBV(lambda_a) (Alg. 1). The MDP
// is deterministic and the state is a set, so transitions are memoised under a
// Zobrist hash of the set (64-bit; a collision would need two of the ~1e6
// visited states to share 64 random bits). The BoundaryCover is advanced only
// on a cache miss, replaying the selections since its last use.
class ViewPlanningEnv final : public Environment {
 public:
  ViewPlanningEnv(const Instance& inst, std::vector<double> lambdas, double required, std::uint64_t seed);
  int num_inputs() const override { return static_cast<int>(inst_.num_views()); }
  int num_actions() const override { return static_cast<int>(lambdas_.size()); }
  int num_starts() const override { return static_cast<int>(inst_.num_views()); }
  void reset(std::int32_t start) override;
  bool terminal() override;
  const std::vector<std::int32_t>& active() const override { return state_; }
  std::int32_t peek(int action) override;
  void step(int action) override;

  // Alg. 1 as written for NBV(0) too (BoundaryCover::set_overlap_at_zero).
  void set_overlap_at_zero(bool on);
  // Another coverage target (train at one rcc, plan at another): the
  // memoised transitions stay, the terminal flags are forgotten.
  void set_required(double required);

  std::size_t cache_size() const { return cache_.size(); }
  std::size_t misses() const { return misses_; }
  double nbv_seconds() const { return nbv_seconds_; }

 private:
  struct Entry {
    std::int8_t terminal = -1;       // -1 unknown
    std::vector<std::int32_t> next;  // per action; -2 unknown, -1 none
  };
  Entry& entry();
  void materialise();

  const Instance& inst_;
  std::vector<double> lambdas_;
  double required_;
  std::vector<std::uint64_t> zobrist_;
  std::vector<std::int32_t> state_;
  std::uint64_t key_ = 0;
  std::unordered_map<std::uint64_t, Entry> cache_;
  BoundaryCover bc_;
  std::size_t synced_ = 0;  // how many of state_ bc_ holds; SIZE_MAX = stale
  std::size_t misses_ = 0;
  double nbv_seconds_ = 0;
};

}  // namespace vp::rl
