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
#include <vector>

#include "instance/instance.hpp"

namespace vp {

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
