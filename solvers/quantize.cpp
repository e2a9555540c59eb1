#include "solvers/quantize.hpp"

#include <tbb/parallel_for.h>

namespace vp {

namespace {
constexpr std::size_t kBlock = 8192;  // values per block

// Runs body(begin, end, block) over fixed blocks of [0, n): on the cores when
// there are several blocks, else inline.
template <class F>
void for_blocks(std::size_t n, F body) {
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  auto one = [&](std::size_t b) { body(b * kBlock, std::min(n, (b + 1) * kBlock), b); };
  if (blocks > 2)
    tbb::parallel_for(std::size_t(0), blocks, one);
  else
    for (std::size_t b = 0; b < blocks; ++b) one(b);
}

// The largest value, by blocks (max is exact in any order).
double largest(const std::vector<double>& v) {
  std::vector<double> part((v.size() + kBlock - 1) / kBlock, 0.0);
  for_blocks(v.size(), [&](std::size_t a, std::size_t e, std::size_t b) {
    // Four chains: one max chain is bound by the latency of each max.
    double m[4] = {0, 0, 0, 0};
    std::size_t i = a;
    for (; i + 4 <= e; i += 4)
      for (std::size_t u = 0; u < 4; ++u) m[u] = std::max(m[u], v[i + u]);
    for (; i < e; ++i) m[0] = std::max(m[0], v[i]);
    part[b] = std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
  });
  double m = 0;
  for (double x : part) m = std::max(m, x);
  return m;
}
}  // namespace

QuantizedWeights::QuantizedWeights(const Instance& inst) {
  area_quantum = quantum_for(largest(inst.face_weight));
  const double scale = 1.0 / area_quantum;  // a power of two: exact
  const std::size_t m = inst.num_faces();
  weight.resize(m);
  // Every face coverable (the usual case): no per-face test.
  const bool all = inst.num_coverable() == m;
  std::vector<double> part((m + kBlock - 1) / kBlock, 0.0);
  for_blocks(m, [&](std::size_t a, std::size_t e, std::size_t b) {
    // The rounding in a loop of its own, which the compiler vectorises; the
    // sum in four chains (integer-valued: exact in any order).
    const double* in = inst.face_weight.data();
    double* out = weight.data();
    for (std::size_t i = a; i < e; ++i) out[i] = round_quantum(in[i] * scale);
    double s[4] = {0, 0, 0, 0};
    if (all) {
      std::size_t i = a;
      for (; i + 4 <= e; i += 4)
        for (std::size_t u = 0; u < 4; ++u) s[u] += out[i + u];
      for (; i < e; ++i) s[0] += out[i];
    } else {
      for (std::size_t i = a; i < e; ++i)
        if (inst.coverable(FaceId(static_cast<std::int32_t>(i)))) s[i % 4] += out[i];
    }
    part[b] = (s[0] + s[1]) + (s[2] + s[3]);
  });
  for (double x : part) coverable += x;
}

Quantized::Quantized(const Instance& inst) : QuantizedWeights(inst) {
  length_quantum = quantum_for(largest(inst.edge_length));
  const double scale = 1.0 / length_quantum;
  length.resize(inst.num_edges());
  for_blocks(length.size(), [&](std::size_t a, std::size_t e, std::size_t) {
    const double* in = inst.edge_length.data();
    double* out = length.data();
    for (std::size_t i = a; i < e; ++i) out[i] = round_quantum(in[i] * scale);
  });
}

}  // namespace vp
