// Exact, order-independent arithmetic for the constructive solvers. Face
// weights and edge lengths are rounded to integer multiples of a quantum (a
// power of two, 2^-30 to 2^-29 of the largest), so every sum of them is an
// integer below 2^53 and double arithmetic on it is exact: gains maintained
// by decrement, areas and boundary lengths reached by different selection
// orders are bit-identical.
// That makes Kaba's MDP transitions a function of the set of chosen views (the
// RL agents memoise them) and makes greedy and NBV(0) agree bit for bit.
// Valid for up to 2^23 faces and edges.
#pragma once
#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "instance/instance.hpp"

namespace vp {

// Sum of term(face index) over `faces` (FaceIds or the instance's 16-bit
// indices: Instance::visit_faces_of) in four independent accumulators rather
// than one floating-point add chain, which halves the time of a pass over
// the nonzeros (docs/performance.md). term is called once per face, in order. Exact, and so
// independent of the order, when the terms are quantized (below).
template <class Ids, class Term>
double four_sums(Ids faces, Term term) {
  double g[4] = {0, 0, 0, 0};
  std::size_t k = 0;
  for (; k + 4 <= faces.size(); k += 4)
    for (std::size_t u = 0; u < 4; ++u) g[u] += term(index_of(faces[k + u]));
  for (; k < faces.size(); ++k) g[0] += term(index_of(faces[k]));
  return (g[0] + g[1]) + (g[2] + g[3]);
}

// Sum of weights[f] over `faces`.
template <class Ids>
double weight_sum(Ids faces, const std::vector<double>& weights) {
  return four_sums(faces, [&](std::size_t i) { return weights[i]; });
}

// x rounded to the nearest integer, for 0 <= x < 2^51: adding and removing
// 2^52 leaves no fraction bits. std::round is a libm call on baseline x86-64
// (no SSE4.1), which made quantizing a tenth of a greedy run.
inline double round_quantum(double x) {
  constexpr double shift = 0x1p52;
  return (x + shift) - shift;
}

// The quantum for values up to vmax: the power of two that puts vmax in
// [2^29, 2^30) quanta, so that dividing by it is exact scaling.
inline double quantum_for(double vmax) { return vmax > 0 ? std::ldexp(1.0, std::ilogb(vmax) - 29) : 1.0; }

// Face weights only: what the covering solvers (greedy) need.
struct QuantizedWeights {
  double area_quantum = 1;
  std::vector<double> weight;  // integer-valued, by face
  double coverable = 0;        // quantized weight of the coverable faces

  // Large instances are quantized on all cores, in blocks fixed by the
  // instance (exact sums: the same for any thread count).
  explicit QuantizedWeights(const Instance& inst);

  // The target in quanta, with a margin of one quantum per face so that
  // meeting it in quanta implies meeting `required` with the true weights;
  // never more than all coverable faces.
  double required(double required_weight, std::size_t faces) const {
    return std::min(std::ceil(required_weight / area_quantum) + static_cast<double>(faces), coverable);
  }
};

// Weights and edge lengths: what the boundary-aware solvers (Kaba eq. 3-4) need.
struct Quantized : QuantizedWeights {
  double length_quantum = 1;
  std::vector<double> length;  // integer-valued, by edge

  explicit Quantized(const Instance& inst);
};

}  // namespace vp
