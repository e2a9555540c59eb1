// One scatter of integer sums split over the cores, as greedy's coverings and
// lambda-greedy's large selections do it: the range is cut into chunks that
// run on whichever thread is free (a thread that wakes late takes fewer), each
// adding into the array of its arena slot; the used arrays are then added
// into the target and zeroed. Integer sums, so the result is the same for any
// thread count and any chunk-to-thread assignment.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace vp {

class ThreadSums {
 public:
  // body(begin, end, acc) adds into acc (width entries) for [begin, end) of
  // [0, size); then every slot's sums go into target[0, width). The per-slot
  // arrays are allocated on the first call, sized by the arena's concurrency.
  void run(std::size_t size, std::size_t chunks, std::size_t width, std::int64_t* target,
           const std::function<void(std::size_t, std::size_t, std::int64_t*)>& body) {
    run(size, chunks, width, std::span<std::int64_t* const>(&target, 1), body);
  }
  // The same for several targets of width entries each: acc holds them one
  // after the other (target t at acc + t * width).
  void run(std::size_t size, std::size_t chunks, std::size_t width, std::span<std::int64_t* const> targets,
           const std::function<void(std::size_t, std::size_t, std::int64_t*)>& body);

 private:
  std::vector<std::vector<std::int64_t>> sums_;  // per arena slot
  std::vector<char> used_;                       // the slot ran a chunk of this call
};

}  // namespace vp
