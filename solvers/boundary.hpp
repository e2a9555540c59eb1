// Covered area A(X) and boundary length L(X) of the covered submesh, maintained
// incrementally (Kaba et al. 2017, eq. 3-4), and the lambda-greedy next-best-view
// step NBV(lambda) of Kaba Alg. 1. Shared by lambda-greedy, alternating-lambda
// and the RL agents.
//
// Boundary rule for an edge with d adjacent faces of which c are covered: it is
// on bd(X) when c >= 1 and (c < d or d == 1). For manifold meshes this is eq. 4
// exactly (an interior edge is on the boundary when exactly one side is covered;
// a mesh-boundary edge when its face is covered). A non-manifold edge (d > 2)
// counts as boundary while it is partially covered: the covered sheet has a
// rim there. Without adjacency (OR-Library) L = 0 and L^lambda is taken as 1.
//
// Why the boundary gains are cheap to keep exact. For an interior edge e = (f, g)
// the change of L when view w is added depends only on e's covered state:
//   neither face covered: +len for the views that see exactly one of f, g
//                         (the symmetric difference of their view sets);
//   f covered, g not:     -len for the views that see g;
//   both covered:         nothing.
// (A mesh-boundary edge: +len for the views of its face while it is uncovered.)
// Neighbouring faces are seen by nearly the same views, so the symmetric
// differences are short lists, computed once per instance; a selection's
// boundary updates then cost work in proportion to the perimeter of the newly
// covered region, not its area. Area gains are kept exact by subtracting each newly covered
// face's weight from the views that see it (every face-view pair once per
// run, as in greedy). After lazy selections (select_lazy) they are upper
// bounds, since area gains only shrink: NBV then re-evaluates (from per-view
// face bitsets, over the words that still hold an uncovered face) only the
// views whose bound could beat the best (docs/performance.md has the figures).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "instance/instance.hpp"
#include "solvers/quantize.hpp"
#include "solvers/thread_sums.hpp"

namespace vp {

class BoundaryCover {
 public:
  // What the state keeps current, each level including the ones before it
  // (in the manner of OR-tools' SetCoverInvariant consistency levels):
  //  - Covered: the selection, the covered faces and A(X);
  //  - Boundary: L(X) and every view's boundary change;
  //  - Exact: every view's area gain exact (below it, a gain may be an upper
  //    bound: the last exact value, since gains only shrink).
  // reset and select leave Exact; select_lazy leaves Covered (one recompute
  // for a batch of selections), and nbv, reading gains only where a bound
  // could win, makes those it reads exact without raising the level.
  enum class Level { Covered, Boundary, Exact };

  explicit BoundaryCover(const Instance& inst);
  const Instance& instance() const { return inst_; }

  Level level() const { return stale_ ? Level::Covered : bounds_ ? Level::Boundary : Level::Exact; }
  // Brings the state up to `wanted` (nothing when it is there already).
  void recompute(Level wanted);
  // Where the maintained values up to `upto` differ from their definition,
  // recomputed from the covered faces alone (empty: consistent); the level
  // must be at least `upto`. Costs a pass over all edges per view: for tests,
  // and after every operation on small instances (views x (faces + edges)
  // at most 2e6) in builds with VPBENCH_CHECK_STATE (the sanitizer build).
  std::vector<std::string> check(Level upto) const;

  void reset();
  // True when the covered area meets `required` (true weight units), decided
  // exactly on the quantized weights (solvers/quantize.hpp).
  bool meets(double required) const;
  // Needs level Boundary (raises it there first when below).
  void select(ViewId v);
  // Like select, but only covers the faces (level Covered after it: one
  // recompute for a batch of selections, the RL environment rebuilding a
  // state). Same values as select, bit for bit, once recomputed.
  void select_lazy(ViewId v);
  bool selected(ViewId v) const { return selected_[v.index()]; }
  // A(X) and L(X) in true units (the quantized values times their quantum);
  // L needs level Boundary (std::logic_error below it).
  double area() const { return area_ * q_.area_quantum; }
  double boundary() const;
  const std::vector<ViewId>& order() const { return order_; }

  // Area and boundary change if v were added now, exact for every view
  // (delta_area makes v's gain exact; delta_boundary needs level Boundary).
  double delta_area(ViewId v);
  double delta_boundary(ViewId v) const;

  // Kaba eq. 3 for the union with view v: f = A(F u f_v) / L(F u f_v)^lambda,
  // divided by the view cost (1 in the paper's case). Needs level Boundary.
  double score(ViewId v, double lambda);

  // Kaba Alg. 1: the view maximising the score among those overlapping the
  // covered submesh (all views while nothing is covered). By default lambda = 0
  // drops the overlap restriction, so that NBV(0) is exactly Chvatal's greedy
  // step (the paper's "Purely Greedy"); set_overlap_at_zero(true) keeps it
  // for lambda = 0 too, as Alg. 1 is written (the solvers' nbv0=paper).
  // Fallback when no overlapping view adds area: all views. Ties: lowest id.
  // Returns ViewId(-1) when no view adds area. Needs level Boundary.
  ViewId nbv(double lambda);
  void set_overlap_at_zero(bool on) { overlap_at_zero_ = on; }

  // L(X) and the boundary change of v recomputed from scratch, edge by edge
  // from the definition (tests compare them with the maintained values).
  double boundary_from_scratch() const;
  double delta_boundary_from_scratch(ViewId v) const;

 private:
  void require(Level wanted, const char* what) const;
  void check_after(const char* operation) const;
  void build_symmetric_differences();
  void build_view_bits();
  void refresh();  // recompute every boundary gain from the covered state
  void update_open_words();
  // Adds sign x (edge e's contribution to every view's boundary gain in its
  // current covered state); covered_ flags 1 count as covered.
  void apply_edge(std::size_t e, double sign);
  // Flag 1 counts as covered; flag 2 (newly covered) too when with_new.
  void apply_nonmanifold(std::size_t e, double sign, bool with_new);
  // During select: new_faces_[begin, end) covered (flags 2), their weights
  // taken off the views' area gains in gain and their edges' state changes
  // added to the boundary gains in bnd (d_bnd_ and gain_, or a thread's
  // share). Edges with at most two faces; non-manifold ones go through
  // apply_nonmanifold.
  void cover_faces(std::size_t begin, std::size_t end, std::int64_t* gain, std::int64_t* bnd) const;
  template <class Ids>  // ViewIds or the instance's 16-bit indices
  static void add_to(Ids views, std::int64_t d, std::int64_t* acc) {
    for (auto w : views) acc[index_of(w)] += d;
  }
  // d to every view that sees face f, through the instance's shortest ids.
  void add_to_views_of(FaceId f, std::int64_t d, std::int64_t* acc) const {
    inst_.visit_views_of(f, [&](auto views) { add_to(views, d, acc); });
  }
  double exact_gain(std::size_t j);  // quantized, from the bitsets unless fresh
  bool overlaps(std::size_t j);      // does view j see a covered face?
  double score_with(std::size_t j, double gain, double lambda) const;
  bool on_boundary(std::size_t e, int covered) const {
    int d = static_cast<int>(degree_[e]);
    return covered >= 1 && (covered < d || d == 1);
  }

  const Instance& inst_;
  Quantized q_;
  std::vector<std::int32_t> degree_;
  std::vector<std::int32_t> rim_edges_;  // mesh-boundary edges (one face)
  bool has_nonmanifold_ = false;         // an edge with more than two faces
  // Selections with at least this many face-view pairs may split over the
  // cores (the hand-over to the threads), as greedy's coverings.
  static constexpr double kParallelPairs = 4096;
  // Per degree-2 edge: the views that see exactly one of its faces (CSR).
  std::vector<std::int64_t> sd_offsets_;
  std::vector<ViewId> sd_views_;
  // The empty state's gains: instance constants, computed once.
  std::vector<std::int64_t> gain0_;
  std::vector<std::int64_t> d_bnd0_;
  // Per-view face bitsets: exact area gains visit only a view's uncovered faces.
  // An allocator that leaves new elements uninitialised on resize, for
  // buffers written before they are read (view_bits_, each row zeroed by the
  // thread that builds it; the symmetric-difference pieces), keeping the
  // copy semantics of a vector.
  template <class T>
  struct NoInit : std::allocator<T> {
    template <class U>
    struct rebind {
      using other = NoInit<U>;
    };
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
      if constexpr (sizeof...(Args) == 0)
        ::new (static_cast<void*>(p)) U;
      else
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
  };
  std::vector<std::uint64_t, NoInit<std::uint64_t>> view_bits_;  // views x words_
  std::size_t words_ = 0;         // of a face bitset (covered_bits_, a row of view_bits_)
  bool use_bits_ = true;          // else exact gains and overlaps from the face lists
  bool overlap_at_zero_ = false;  // nbv(0) restricted to overlapping views (Alg. 1 as written)

  std::vector<char> selected_, covered_;  // covered_: 0, 1, or 2 while a selection is applied
  std::vector<std::uint64_t> covered_bits_;
  std::vector<std::int32_t> open_words_;            // words of covered_bits_ with an uncovered face
  std::uint32_t open_epoch_ = 0, cover_epoch_ = 0;  // open_words_ is current when equal
  // Quantized boundary change per view, exact after every selection; area
  // gains exact when fresh_ == epoch_ (select keeps them so; select_lazy
  // leaves upper bounds). All integers in quanta, since selections add to
  // them by the hundred thousand and an integer add to memory is one
  // instruction. A gain below gain0_ means the view sees a covered face.
  std::vector<std::int64_t> gain_;
  std::vector<std::int64_t> d_bnd_;
  std::vector<std::uint32_t> fresh_;
  std::uint32_t epoch_ = 0;
  std::vector<char> overlaps_;  // known to see a covered face (monotone until reset)
  struct Candidate {
    double score;
    std::int32_t view;
  };
  std::vector<Candidate> heap_;
  std::vector<std::int32_t> edge_mark_, touched_views_, new_faces_;
  std::vector<int> inc_;  // per-view scratch on non-manifold edges
  ThreadSums split_;      // a large selection's per-thread area and boundary sums
  std::vector<ViewId> order_;
  double area_ = 0, boundary_ = 0;
  std::int32_t stamp_ = 0;
  bool stale_ = false;
  bool bounds_ = false;  // some area gains are upper bounds (a lazy selection since the reset)
};

}  // namespace vp
