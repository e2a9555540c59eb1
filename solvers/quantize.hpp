// Exact, order-independent arithmetic for the constructive solvers. Face
// weights and edge lengths are rounded to integer multiples of a quantum
// (2^-30 of the largest), so every sum of them is an integer below 2^53 and
// double arithmetic on it is exact: gains maintained by decrement, areas and
// boundary lengths reached by different selection orders are bit-identical.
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

// Sum of weights[f] over `faces` in four independent accumulators rather than
// one floating-point add chain (bench_solvers: 0.44 against 0.94 ms over the
// knot's nonzeros). Exact, and so independent of the order, when the weights
// are quantized (below).
inline double weight_sum(std::span<const FaceId> faces, const std::vector<double>& weights) {
  double g[4] = {0, 0, 0, 0};
  std::size_t k = 0;
  for (; k + 4 <= faces.size(); k += 4)
    for (std::size_t u = 0; u < 4; ++u) g[u] += weights[faces[k + u].index()];
  for (; k < faces.size(); ++k) g[0] += weights[faces[k].index()];
  return (g[0] + g[1]) + (g[2] + g[3]);
}

struct Quantized {
  double area_quantum = 1, length_quantum = 1;
  std::vector<double> weight;  // integer-valued, by face
  std::vector<double> length;  // integer-valued, by edge
  double coverable = 0;        // quantized weight of the coverable faces

  explicit Quantized(const Instance& inst) {
    double wmax = 0, lmax = 0;
    for (double w : inst.face_weight) wmax = std::max(wmax, w);
    for (double l : inst.edge_length) lmax = std::max(lmax, l);
    if (wmax > 0) area_quantum = std::ldexp(wmax, -30);
    if (lmax > 0) length_quantum = std::ldexp(lmax, -30);
    weight.resize(inst.num_faces());
    for (std::size_t i = 0; i < weight.size(); ++i) {
      weight[i] = std::round(inst.face_weight[i] / area_quantum);
      if (inst.coverable(FaceId(static_cast<std::int32_t>(i)))) coverable += weight[i];
    }
    length.resize(inst.num_edges());
    for (std::size_t e = 0; e < length.size(); ++e) length[e] = std::round(inst.edge_length[e] / length_quantum);
  }

  // The target in quanta, with a margin of one quantum per face so that
  // meeting it in quanta implies meeting `required` with the true weights;
  // never more than all coverable faces.
  double required(double required_weight, std::size_t faces) const {
    return std::min(std::ceil(required_weight / area_quantum) + static_cast<double>(faces), coverable);
  }
};

}  // namespace vp
