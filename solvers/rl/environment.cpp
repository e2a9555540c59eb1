#include "solvers/rl/environment.hpp"

#include <chrono>

namespace vp::rl {

ViewPlanningEnv::ViewPlanningEnv(const Instance& inst, std::vector<double> lambdas, double required, std::uint64_t seed)
    : inst_(inst), lambdas_(std::move(lambdas)), required_(required), zobrist_(inst.num_views()), bc_(inst) {
  std::uint64_t s = seed ^ 0x5bd1e995u;
  for (auto& z : zobrist_) {
    std::uint64_t x = (s += 0x9e3779b97f4a7c15ULL);
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    z = x ^ (x >> 31);
  }
  synced_ = SIZE_MAX;
}

void ViewPlanningEnv::set_overlap_at_zero(bool on) {
  bc_.set_overlap_at_zero(on);
  cache_.clear();
  synced_ = SIZE_MAX;
}

void ViewPlanningEnv::set_required(double required) {
  required_ = required;
  for (auto& [key, e] : cache_) e.terminal = -1;
}

void ViewPlanningEnv::reset(std::int32_t start) {
  state_.assign(1, start);
  key_ = zobrist_[start];
  synced_ = SIZE_MAX;
}

ViewPlanningEnv::Entry& ViewPlanningEnv::entry() {
  auto [it, inserted] = cache_.try_emplace(key_);
  if (inserted) it->second.next.assign(lambdas_.size(), -2);
  return it->second;
}

void ViewPlanningEnv::materialise() {
  // Bring the BoundaryCover to the current state: replay from scratch when it
  // holds another branch, else only the selections since it was last used.
  if (synced_ == SIZE_MAX || synced_ > state_.size() || bc_.order().size() != synced_ ||
      (synced_ > 0 && bc_.order()[synced_ - 1].value() != state_[synced_ - 1])) {
    bc_.reset();
    synced_ = 0;
  }
  // Many views at once: cover their faces, then recompute the boundary gains
  // once from the edges of the uncovered faces (select_lazy); a few: the
  // incremental update, whose cost shrinks with each view (the crossover of ~4
  // views was measured before both became cheaper, docs/performance.md).
  const bool many = state_.size() - synced_ > 4;
  for (; synced_ < state_.size(); ++synced_) {
    if (many)
      bc_.select_lazy(ViewId(state_[synced_]));
    else
      bc_.select(ViewId(state_[synced_]));
  }
}

bool ViewPlanningEnv::terminal() {
  Entry& e = entry();
  if (e.terminal < 0) {
    auto t0 = std::chrono::steady_clock::now();
    materialise();
    e.terminal = bc_.meets(required_) ? 1 : 0;
    nbv_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return e.terminal == 1;
}

std::int32_t ViewPlanningEnv::peek(int a) {
  Entry& e = entry();
  if (e.next[a] == -2) {
    auto t0 = std::chrono::steady_clock::now();
    materialise();
    ++misses_;
    bc_.recompute(BoundaryCover::Level::Boundary);
    std::int32_t v = bc_.nbv(lambdas_[a]).value();
    nbv_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    e.next[a] = v;  // unordered_map references survive rehashing
    return v;
  }
  return e.next[a];
}

void ViewPlanningEnv::step(int a) {
  std::int32_t v = peek(a);
  if (v < 0) return;
  state_.push_back(v);
  key_ ^= zobrist_[v];
}

}  // namespace vp::rl
