// The exact integer program of an instance, in one place for every user: CBC
// (ilp-cbc, exact), Clp's LP relaxation (exact's bound), and the model files
// written by `vpbench convert --to mps|lp` (docs/formats.md, "Exact models").
//   rcc = 1:  min sum_j c_j x_j  s.t.  sum_{j in V(i)} x_j >= 1 for every coverable face i
//   rcc < 1:  min sum_j c_j x_j  s.t.  y_i - sum_{j in V(i)} x_j <= 0   (y_i: face i counts as covered)
//                                      sum_i a_i y_i >= R,  R = rcc * A_coverable * (1 - 1e-9)
//             x_j in {0,1}, 0 <= y_i <= 1 (y may stay continuous: with x integral
//             y_i = 1 is reachable exactly when some chosen view sees i)
// R carries the verifier's relative tolerance (solution/verify.hpp), so the
// model's feasible covers are exactly the ones `vpbench verify` accepts.
#pragma once
#include <CoinPackedMatrix.hpp>

#include <string>
#include <vector>

#include "instance/instance.hpp"
#include "solvers/model_export.hpp"

namespace vp {

struct CoverModel {
  int views = 0;            // columns 0..views-1 are x_j
  std::vector<int> faces;   // row k (and, for rcc < 1, column views + k) is this coverable face
  bool partial = false;     // rcc < 1: y columns, linking rows, one coverage row last
  double required = 0;      // R (rcc < 1)
  CoinPackedMatrix matrix;  // row-ordered
  std::vector<double> col_lo, col_hi, obj, row_lo, row_hi;
  std::vector<char> integer;  // per column
  int columns() const { return static_cast<int>(col_lo.size()); }
  int rows() const { return static_cast<int>(row_lo.size()); }
};

CoverModel build_cover_model(const Instance& inst, double rcc);

}  // namespace vp
