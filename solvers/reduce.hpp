// Exact reductions before solving, valid for the coverage target:
//  - faces seen by no view dropped; faces with identical view sets merged,
//    weights added (any rcc: covering one covers all);
//  - rcc = 1 only: dominated rows dropped (row i whose views include all views
//    of another row k is covered whenever k is), then dominated columns (view j
//    whose faces are a subset of view k's with c_k <= c_j; ties keep the lower id).
// At rcc = 1 the reduced instance is then split into independent components
// (solvers/components.hpp), solved separately by run_solver.
// The reduced instance has no adjacency or geometry. Results map back to
// original view ids in one place: Reduction::original_view.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "instance/instance.hpp"

namespace vp {

struct Reduction {
  std::unique_ptr<Instance> reduced;  // null: the identity (solve the original)
  std::vector<ViewId> view_map;       // reduced view -> original view
  std::string summary;
  ViewId original_view(ViewId v) const { return reduced ? view_map[v.index()] : v; }
};

Reduction identity_reduction(const Instance& inst);
Reduction reduce_instance(const Instance& inst, double rcc);

}  // namespace vp
