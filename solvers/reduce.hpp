// Exact reductions before solving, valid for the coverage target:
//  - faces seen by no view dropped; faces with identical view sets merged,
//    weights added (any rcc: covering one covers all);
//  - rcc = 1 only: dominated rows dropped (row i whose views include all views
//    of another row k is covered whenever k is), then dominated columns (view j
//    whose faces are a subset of view k's with c_k <= c_j; ties keep the lower id).
// Both dominance passes are complete (every dominated row and column goes)
// whenever the rows' view bitsets fit in kBitsetBytes; beyond that a work
// budget bounds them, which may leave some in place (still exact).
// At rcc = 1 the reduced instance is then split into independent components
// (solvers/components.hpp), solved separately by run_solver.
// The reduced instance has no adjacency or geometry. Results map back to
// original ids in one place: Reduction::original_view for views,
// Reduction::lift_multipliers for the dual multipliers of a bound certificate.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "instance/instance.hpp"

namespace vp {

struct ReductionStats {
  std::size_t views = 0, coverable_faces = 0;  // before
  std::size_t rows_merged = 0;                 // distinct rows after merging identical ones
  std::size_t rows_dominated = 0, cols_dominated = 0, cols_empty = 0;
  bool complete = true;  // false: a work budget stopped a dominance pass
  double seconds = 0;
};

struct Reduction {
  std::unique_ptr<Instance> reduced;      // null: the identity (solve the original)
  std::vector<ViewId> view_map;           // reduced view -> original view
  std::vector<std::int32_t> row_of_face;  // original face -> reduced face, -1 when dropped
  ReductionStats stats;
  std::string summary;
  ViewId original_view(ViewId v) const { return reduced ? view_map[v.index()] : v; }
  // Multipliers u of the reduced rows as multipliers of the original faces:
  // each row's value split over its faces in proportion to their weights
  // (equally where the row weighs 0). Every view's sum over its faces and the
  // coverage knapsack of the bound are then those of the reduced problem, and
  // a dropped (dominated) row gets 0, so the bound does not change.
  std::vector<double> lift_multipliers(const Instance& original, const std::vector<double>& reduced_u) const;
};

Reduction identity_reduction(const Instance& inst);
Reduction reduce_instance(const Instance& inst, double rcc);

// The most memory reduce_instance can take beside `inst`: a reduced copy as
// large as the original (both directions and their 16-bit copies, 12 bytes
// a nonzero, and ~100 bytes a face) and its row lists (4 bytes a nonzero).
double reduction_bytes(const Instance& inst);

}  // namespace vp
