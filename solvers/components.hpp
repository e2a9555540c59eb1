// Independent components of the face-view incidence (the bipartite graph of
// views and the faces they see), by CXSparse's strongly connected components
// of the symmetric block matrix [0 A; A^T 0]. For full cover (rcc = 1) the
// components are independent problems: solved separately, answers merged.
#pragma once
#include <vector>

#include "instance/instance.hpp"

namespace vp {

struct Components {
  int count = 0;             // components holding at least one face
  std::vector<int> of_view;  // component id, or -1 for a view that sees nothing
  std::vector<int> of_face;  // component id, or -1 for an uncoverable face
};

Components independent_components(const Instance& inst);

}  // namespace vp
