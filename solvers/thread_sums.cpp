#include "solvers/thread_sums.hpp"

#include <algorithm>

#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

namespace vp {

void ThreadSums::run(std::size_t size, std::size_t chunks, std::size_t width, std::span<std::int64_t* const> targets,
                     const std::function<void(std::size_t, std::size_t, std::int64_t*)>& body) {
  const auto slots = static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency()));
  if (sums_.size() < slots) {
    sums_.resize(slots);
    used_.resize(slots, 0);
  }
  const std::size_t total = width * targets.size();
  for (auto& s : sums_) s.resize(std::max(s.size(), total), 0);
  tbb::parallel_for(
      std::size_t(0), chunks,
      [&](std::size_t c) {
        const auto slot = static_cast<std::size_t>(tbb::this_task_arena::current_thread_index());
        used_[slot] = 1;
        body(size * c / chunks, size * (c + 1) / chunks, sums_[slot].data());
      },
      tbb::simple_partitioner());
  for (std::size_t p = 0; p < slots; ++p) {
    if (!used_[p]) continue;
    used_[p] = 0;
    for (std::size_t t = 0; t < targets.size(); ++t)
      for (std::size_t j = 0; j < width; ++j) {
        targets[t][j] += sums_[p][t * width + j];
        sums_[p][t * width + j] = 0;
      }
  }
}

}  // namespace vp
