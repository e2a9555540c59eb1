// CXSparse in its own translation unit: cs.h defines a macro `cs`.
#include "solvers/components.hpp"

#include <cs.h>

#include <algorithm>
#include <stdexcept>

namespace vp {

Components independent_components(const Instance& inst) {
  const int n = static_cast<int>(inst.num_views()), m = static_cast<int>(inst.num_faces());
  const int dim = n + m;
  // The pattern of [0 A; A^T 0] in compressed columns, written straight from
  // the instance's two incidence lists (view columns, then face columns; both
  // sorted): no triplets to compress, which through cs_entry and
  // cs_compress cost more than solving small instances.
  cs_di* a = cs_di_spalloc(dim, dim, static_cast<int>(2 * inst.nnz()), 0, 0);
  if (!a) throw std::bad_alloc();
  int k = 0;
  for (int j = 0; j < n; ++j) {
    a->p[j] = k;
    for (FaceId f : inst.faces_of(ViewId(j))) a->i[k++] = n + f.value();
  }
  for (int i = 0; i < m; ++i) {
    a->p[n + i] = k;
    for (ViewId v : inst.views_of(FaceId(i))) a->i[k++] = v.value();
  }
  a->p[dim] = k;
  cs_did* d = cs_di_scc(a);
  if (!d) {
    cs_di_spfree(a);
    throw std::bad_alloc();
  }
  Components c;
  c.of_view.assign(n, -1);
  c.of_face.assign(m, -1);
  // Number the blocks that contain a face, in order of their smallest view id
  // so that the numbering does not depend on CXSparse's internal order.
  std::vector<int> block_of(dim);
  for (int b = 0; b < d->nb; ++b)
    for (int k = d->r[b]; k < d->r[b + 1]; ++k) block_of[d->p[k]] = b;
  cs_di_dfree(d);
  cs_di_spfree(a);
  std::vector<int> id(dim, -1);
  for (int j = 0; j < n; ++j) {
    if (inst.faces_of(ViewId(j)).empty()) continue;
    int b = block_of[j];
    if (id[b] < 0) id[b] = c.count++;
    c.of_view[j] = id[b];
  }
  for (int i = 0; i < m; ++i)
    if (inst.coverable(FaceId(i))) c.of_face[i] = id[block_of[n + i]];
  return c;
}

}  // namespace vp
