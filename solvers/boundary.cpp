#include "solvers/boundary.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <iterator>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace vp {

namespace {
constexpr std::size_t words_for(std::size_t bits) { return (bits + 63) / 64; }

// One round of a 64 x 64 bit-matrix transpose: swaps the off-diagonal J x J
// blocks of every 2J x 2J block (rows k and k + J, bits selected by m).
template <int J>
void swap_blocks(std::uint64_t a[64], std::uint64_t m) {
  for (int k0 = 0; k0 < 64; k0 += 2 * J)
    for (int k = k0; k < k0 + J; ++k) {
      const std::uint64_t t = ((a[k] >> J) ^ a[k + J]) & m;
      a[k] ^= t << J;
      a[k + J] ^= t;
    }
}

// Transposes a 64 x 64 bit matrix in place (bit c of row r <-> bit r of row c)
// by swapping ever smaller off-diagonal blocks (Warren, Hacker's Delight,
// §7-3): 6 rounds of 32 masked swaps instead of 4096 bit moves. Each round's
// block size is a template constant so that its loop unrolls (twice as fast
// as with the size as a loop variable).
void transpose64(std::uint64_t a[64]) {
  swap_blocks<32>(a, 0x00000000FFFFFFFFULL);
  swap_blocks<16>(a, 0x0000FFFF0000FFFFULL);
  swap_blocks<8>(a, 0x00FF00FF00FF00FFULL);
  swap_blocks<4>(a, 0x0F0F0F0F0F0F0F0FULL);
  swap_blocks<2>(a, 0x3333333333333333ULL);
  swap_blocks<1>(a, 0x5555555555555555ULL);
}
}  // namespace

BoundaryCover::BoundaryCover(const Instance& inst)
    : inst_(inst),
      q_(inst),
      degree_(inst.num_edges(), 0),
      gain0_(inst.num_views(), 0),
      selected_(inst.num_views(), 0),
      covered_(inst.num_faces(), 0),
      covered_bits_(words_for(inst.num_faces()), 0),
      d_bnd_(inst.num_views(), 0),
      fresh_(inst.num_views(), 0),
      overlaps_(inst.num_views(), 0),
      edge_mark_(inst.num_edges(), 0),
      inc_(inst.num_views(), 0) {
  for (std::size_t e = 0; e < inst.num_edges(); ++e) {
    degree_[e] = static_cast<std::int32_t>(inst.faces_of_edge(EdgeId(static_cast<std::int32_t>(e))).size());
    if (degree_[e] == 1) rim_edges_.push_back(static_cast<std::int32_t>(e));
    has_nonmanifold_ = has_nonmanifold_ || degree_[e] > 2;
  }
  build_view_bits();
  build_symmetric_differences();
  // The empty state's boundary gains: every view's own perimeter L(S_j) (the
  // degree-2 edges were added while their symmetric differences were built).
  for (std::size_t e = 0; e < inst.num_edges(); ++e)
    if (degree_[e] != 2) apply_edge(e, 1.0);
  d_bnd0_ = d_bnd_;
  reset();
}

void BoundaryCover::build_symmetric_differences() {
  sd_offsets_.assign(inst_.num_edges() + 1, 0);
  // Each face's view set as a bitset (the transpose of the view bitsets, in
  // 64 x 64 blocks); the symmetric difference of an edge's two faces is then a
  // few word XORs.
  const std::size_t w = words_for(inst_.num_views());
  if (w == 0 || inst_.num_edges() == 0) return;
  if (!use_bits_) {
    // Sets too sparse for bitsets: merge the two faces' sorted view lists.
    std::vector<ViewId> sd;
    for (std::size_t e = 0; e < inst_.num_edges(); ++e) {
      if (degree_[e] == 2) {
        auto fs = inst_.faces_of_edge(EdgeId(static_cast<std::int32_t>(e)));
        auto a = inst_.views_of(fs[0]), b = inst_.views_of(fs[1]);
        std::size_t i = sd.size();
        std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(sd));
        for (; i < sd.size(); ++i) d_bnd_[sd[i].index()] += static_cast<std::int64_t>(q_.length[e]);
      }
      sd_offsets_[e + 1] = static_cast<std::int64_t>(sd.size());
    }
    sd_views_ = std::move(sd);
    return;
  }
  // Both passes are split over the cores (TBB) into pieces fixed by the
  // instance alone, and joined in order: the lists are the same for any
  // thread count, and the sums are exact in quanta.
  // Every word is written by the transposes: no zeroing first.
  auto bits = std::make_unique_for_overwrite<std::uint64_t[]>(inst_.num_faces() * w);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, words_, 16), [&](const tbb::blocked_range<std::size_t>& r) {
    std::uint64_t block[64];
    for (std::size_t fb = r.begin(); fb != r.end(); ++fb)
      for (std::size_t vb = 0; vb < w; ++vb) {
        for (std::size_t k = 0; k < 64; ++k) {
          const std::size_t j = vb * 64 + k;
          block[k] = j < inst_.num_views() ? view_bits_[j * words_ + fb] : 0;
        }
        transpose64(block);
        for (std::size_t c = 0; c < 64 && fb * 64 + c < inst_.num_faces(); ++c) bits[(fb * 64 + c) * w + vb] = block[c];
      }
  });
  constexpr std::size_t kEdgesPerPiece = 2048;
  const std::size_t pieces = (inst_.num_edges() + kEdgesPerPiece - 1) / kEdgesPerPiece;
  struct Piece {
    std::vector<std::int32_t, NoInit<std::int32_t>> views;  // grown without zeroing
    std::vector<double> perimeter;                          // the empty state: each view sees exactly one side or none
  };
  // A word's first four views are written without a loop branch (most words
  // hold 0-3; a loop per word mispredicts its exit): every slot is written,
  // with its edge's length, and the count advances only for a real one; the
  // perimeter sums follow in one loop over the piece. ctz of x | 2^63 is
  // ctz(x) for x != 0, and defined for x = 0 (std::countr_zero adds a test
  // for 0 on baseline x86-64).
  constexpr std::size_t kSlots = 4;
  std::vector<Piece> piece(pieces);
  tbb::parallel_for(std::size_t(0), pieces, [&](std::size_t p) {
    Piece& out = piece[p];
    out.perimeter.assign(inst_.num_views(), 0.0);
    std::vector<double, NoInit<double>> lens;
    // Room for 8 views an edge (the knot averages 6), grown if needed.
    out.views.resize(8 * kEdgesPerPiece + w * 64);
    lens.resize(out.views.size());
    std::size_t n = 0;
    const std::size_t end = std::min(inst_.num_edges(), (p + 1) * kEdgesPerPiece);
    for (std::size_t e = p * kEdgesPerPiece; e < end; ++e) {
      if (degree_[e] == 2) {
        if (out.views.size() < n + w * 64) {
          out.views.resize(2 * (n + w * 64));
          lens.resize(out.views.size());
        }
        std::int32_t* buf = out.views.data();
        double* lb = lens.data();
        auto fs = inst_.faces_of_edge(EdgeId(static_cast<std::int32_t>(e)));
        const std::uint64_t* a = &bits[fs[0].index() * w];
        const std::uint64_t* b = &bits[fs[1].index() * w];
        const double len = q_.length[e];
        for (std::size_t k = 0; k < w; ++k) {
          std::uint64_t x = a[k] ^ b[k];
          for (std::size_t u = 0; u < kSlots; ++u) {
            buf[n] = static_cast<std::int32_t>(k * 64 +
                                               static_cast<std::size_t>(__builtin_ctzll(x | (std::uint64_t{1} << 63))));
            lb[n] = len;
            n += x != 0;
            x &= x - 1;
          }
          for (; x != 0; x &= x - 1) {
            buf[n] = static_cast<std::int32_t>(k * 64 + static_cast<std::size_t>(__builtin_ctzll(x)));
            lb[n++] = len;
          }
        }
      }
      sd_offsets_[e + 1] = static_cast<std::int64_t>(n);  // within the piece, for now
    }
    out.views.resize(n);
    for (std::size_t i = 0; i < n; ++i) out.perimeter[static_cast<std::size_t>(out.views[i])] += lens[i];
  });
  std::size_t total = 0;
  for (std::size_t p = 0; p < pieces; ++p) {
    const std::size_t end = std::min(inst_.num_edges(), (p + 1) * kEdgesPerPiece);
    for (std::size_t e = p * kEdgesPerPiece; e < end; ++e) sd_offsets_[e + 1] += static_cast<std::int64_t>(total);
    total += piece[p].views.size();
    for (std::size_t j = 0; j < inst_.num_views(); ++j) d_bnd_[j] += static_cast<std::int64_t>(piece[p].perimeter[j]);
  }
  sd_views_.resize(total);
  tbb::parallel_for(std::size_t(0), pieces, [&](std::size_t p) {
    std::transform(piece[p].views.begin(), piece[p].views.end(),
                   sd_views_.begin() + sd_offsets_[std::min(inst_.num_edges(), p * kEdgesPerPiece)],
                   [](std::int32_t v) { return ViewId(v); });
  });
}

void BoundaryCover::build_view_bits() {
  // Every view's faces as a bitset over the faces, and the empty state's area
  // gains, every view's own weight, in the same pass (exact sums of quantized
  // weights, so the order does not matter).
  words_ = words_for(inst_.num_faces());
  // Bitsets only where they are at most twice the size of the sets (4 bytes
  // per nonzero): dense view-planning instances use them, an OR-Library file
  // with a million sparse columns keeps its lists.
  use_bits_ = static_cast<double>(inst_.num_views()) * static_cast<double>(words_) * 8.0 <=
              8.0 * static_cast<double>(inst_.nnz());
  if (!use_bits_) {
    for (std::size_t j = 0; j < inst_.num_views(); ++j)
      gain0_[j] =
          static_cast<std::int64_t>(weight_sum(inst_.faces_of(ViewId(static_cast<std::int32_t>(j))), q_.weight));
    return;
  }
  // Not zeroed here: each row is zeroed by the thread that builds it, just
  // before (one core's memset of the whole array was 5 % of the set-up).
  view_bits_.resize(inst_.num_views() * words_);
  tbb::parallel_for(std::size_t(0), inst_.num_views(), [&](std::size_t j) {
    std::uint64_t* row = &view_bits_[j * words_];
    std::fill(row, row + words_, std::uint64_t{0});
    // Without a branch on the word changing (the faces are sorted, but how
    // many share a word is irregular): the current word is stored after every
    // face, and restarts when the face is in the next one: faster than the
    // branch, which mispredicts.
    std::size_t word = 0;
    std::uint64_t cur = 0;
    gain0_[j] = inst_.visit_faces_of(ViewId(static_cast<std::int32_t>(j)), [&](auto faces) {
      return static_cast<std::int64_t>(four_sums(faces, [&](std::size_t k) {
        cur = (cur & (0 - static_cast<std::uint64_t>(k / 64 == word))) | (std::uint64_t{1} << (k % 64));
        row[k / 64] = cur;
        word = k / 64;
        return q_.weight[k];
      }));
    });
  });
}

double BoundaryCover::exact_gain(std::size_t j) {
  if (fresh_[j] != epoch_) {
    std::int64_t g = 0;
    if (use_bits_) {
      update_open_words();
      const std::uint64_t* vb = &view_bits_[j * words_];
      for (auto k : open_words_)
        for (std::uint64_t x = vb[k] & ~covered_bits_[k]; x != 0; x &= x - 1)
          g += static_cast<std::int64_t>(
              q_.weight[static_cast<std::size_t>(k) * 64 + static_cast<std::size_t>(std::countr_zero(x))]);
    } else {
      for (FaceId f : inst_.faces_of(ViewId(static_cast<std::int32_t>(j))))
        if (covered_[f.index()] == 0) g += static_cast<std::int64_t>(q_.weight[f.index()]);
    }
    gain_[j] = g;
    fresh_[j] = epoch_;
  }
  return static_cast<double>(gain_[j]);
}

bool BoundaryCover::overlaps(std::size_t j) {
  if (overlaps_[j] || gain_[j] < gain0_[j]) return true;
  bool any = false;
  if (use_bits_) {
    const std::uint64_t* vb = &view_bits_[j * words_];
    for (std::size_t k = 0; k < words_ && !any; ++k) any = (vb[k] & covered_bits_[k]) != 0;
  } else {
    for (FaceId f : inst_.faces_of(ViewId(static_cast<std::int32_t>(j))))
      if (covered_[f.index()] != 0) {
        any = true;
        break;
      }
  }
  if (any) overlaps_[j] = 1;
  return any;
}

void BoundaryCover::reset() {
  std::fill(selected_.begin(), selected_.end(), 0);
  std::fill(covered_.begin(), covered_.end(), 0);
  std::fill(covered_bits_.begin(), covered_bits_.end(), 0);
  // Bits past the last face count as covered, so that a word is full exactly
  // when all its faces are covered.
  if (inst_.num_faces() % 64 != 0) covered_bits_.back() = ~std::uint64_t{0} << (inst_.num_faces() % 64);
  open_words_.resize(words_);
  for (std::size_t k = 0; k < words_; ++k) open_words_[k] = static_cast<std::int32_t>(k);
  std::fill(overlaps_.begin(), overlaps_.end(), 0);
  gain_ = gain0_;
  ++epoch_;
  open_epoch_ = ++cover_epoch_;
  std::fill(fresh_.begin(), fresh_.end(), epoch_);
  d_bnd_ = d_bnd0_;
  stale_ = false;
  bounds_ = false;
  order_.clear();
  area_ = boundary_ = 0;
  check_after("reset");
}

void BoundaryCover::apply_edge(std::size_t e, double sign) {
  const auto fs = inst_.faces_of_edge(EdgeId(static_cast<std::int32_t>(e)));
  const auto len = static_cast<std::int64_t>(sign * q_.length[e]);
  if (fs.size() == 1) {
    if (covered_[fs[0].index()] != 1) add_to_views_of(fs[0], len, d_bnd_.data());
  } else if (fs.size() == 2) {
    const bool c0 = covered_[fs[0].index()] == 1, c1 = covered_[fs[1].index()] == 1;
    if (!c0 && !c1)
      add_to(std::span<const ViewId>(sd_views_.data() + sd_offsets_[e], sd_views_.data() + sd_offsets_[e + 1]), len,
             d_bnd_.data());
    else if (c0 && !c1)
      add_to_views_of(fs[1], -len, d_bnd_.data());
    else if (!c0 && c1)
      add_to_views_of(fs[0], -len, d_bnd_.data());
  } else if (fs.size() > 2) {
    apply_nonmanifold(e, sign, false);
  }
}

void BoundaryCover::apply_nonmanifold(std::size_t e, double sign, bool with_new) {
  // A view's change depends on how many of the edge's uncovered faces it sees.
  const auto fs = inst_.faces_of_edge(EdgeId(static_cast<std::int32_t>(e)));
  const auto len = static_cast<std::int64_t>(sign * q_.length[e]);
  auto is_covered = [&](FaceId g) { return covered_[g.index()] == 1 || (with_new && covered_[g.index()] == 2); };
  int c = 0;
  for (FaceId g : fs) c += is_covered(g);
  touched_views_.clear();
  for (FaceId g : fs) {
    if (is_covered(g)) continue;
    for (ViewId w : inst_.views_of(g))
      if (inc_[w.index()]++ == 0) touched_views_.push_back(w.value());
  }
  const int before = on_boundary(e, c);
  for (auto w : touched_views_) {
    d_bnd_[w] += len * (static_cast<int>(on_boundary(e, c + inc_[w])) - before);
    inc_[w] = 0;
  }
}

void BoundaryCover::cover_faces(std::size_t begin, std::size_t end, std::int64_t* gain, std::int64_t* bnd) const {
  // covered_: 1 covered before this selection, 2 newly covered by it, 0 not.
  // Each edge of a newly covered face f changes state; with g its other face:
  //   mesh boundary (no g):  -len for the views of f (its rim closes);
  //   g covered before:      +len for the views of f (the half-covered edge closes);
  //   g uncovered:           -len for the views that see exactly one of f, g
  //                          (they no longer open it) and -len for the views
  //                          of g (the edge is now on the boundary unless g is
  //                          added too);
  //   g newly covered too:   -len for the symmetric difference, once (from
  //                          the lower face id).
  // The changes for the views of f are summed first and added in the same
  // pass that takes f's weight off their area gains.
  for (std::size_t k = begin; k < end; ++k) {
    const FaceId f(new_faces_[k]);
    std::int64_t c = 0;
    for (EdgeId e : inst_.edges_of(f)) {
      const auto fs = inst_.faces_of_edge(e);
      const auto len = static_cast<std::int64_t>(q_.length[e.index()]);
      if (fs.size() == 1) {
        c -= len;
      } else if (fs.size() == 2) {
        const FaceId g = fs[0] == f ? fs[1] : fs[0];
        const char s = covered_[g.index()];
        if (s == 1) {
          c += len;
        } else if (s == 0 || f < g) {
          add_to(std::span<const ViewId>(sd_views_.data() + sd_offsets_[e.index()],
                                         sd_views_.data() + sd_offsets_[e.index() + 1]),
                 -len, bnd);
          if (s == 0) add_to_views_of(g, -len, bnd);
        }
      }
    }
    const auto w = static_cast<std::int64_t>(q_.weight[f.index()]);
    inst_.visit_views_of(f, [&](auto views) {
      if (c == 0) {  // most faces: no rim and no covered neighbour
#pragma GCC unroll 8
        for (auto u : views) gain[index_of(u)] -= w;
      } else {
#pragma GCC unroll 8
        for (auto u : views) {
          gain[index_of(u)] -= w;
          bnd[index_of(u)] += c;
        }
      }
    });
  }
}

bool BoundaryCover::meets(double required) const { return area_ >= q_.required(required, inst_.num_faces()); }

void BoundaryCover::require(Level wanted, const char* what) const {
  if (level() < wanted)
    throw std::logic_error(
        fmt::format("BoundaryCover::{} needs the boundary gains: recompute(Level::Boundary) after "
                    "select_lazy",
                    what));
}

void BoundaryCover::recompute(Level wanted) {
  const Level before = level();
  if (wanted != Level::Covered && stale_) refresh();
  if (wanted == Level::Exact && bounds_) {
    for (std::size_t j = 0; j < inst_.num_views(); ++j) exact_gain(j);
    bounds_ = false;
  }
  if (level() != before) check_after("recompute");  // unchanged: nothing new to check
}

void BoundaryCover::check_after(const char* operation) const {
#ifdef VPBENCH_CHECK_STATE
  // The check reads every face and edge for every view: small instances
  // only (OR-Library's rail507, 507 rows but 63 009 columns, is not).
  constexpr double kCheckedWork = 2e6;
  if (static_cast<double>(inst_.num_views()) * static_cast<double>(inst_.num_faces() + inst_.num_edges()) >
      kCheckedWork)
    return;
  const std::vector<std::string> problems = check(level());
  if (!problems.empty()) throw std::logic_error(fmt::format("BoundaryCover after {}: {}", operation, problems.front()));
#else
  (void)operation;
#endif
}

std::vector<std::string> BoundaryCover::check(Level upto) const {
  std::vector<std::string> out;
  if (level() < upto) return {"the state is below the level checked"};
  std::vector<char> covered(inst_.num_faces(), 0);
  std::size_t selected = 0;
  for (ViewId v : order_) {
    if (!selected_[v.index()]) out.push_back(fmt::format("view {} in the order but not flagged", v.value()));
    for (FaceId f : inst_.faces_of(v)) covered[f.index()] = 1;
  }
  for (char c : selected_) selected += c != 0;
  if (selected != order_.size()) out.push_back("selected flags and the order disagree");
  double area = 0;
  for (std::size_t f = 0; f < inst_.num_faces(); ++f) {
    const bool bit = covered_bits_[f / 64] >> (f % 64) & 1;
    if ((covered_[f] == 1) != (covered[f] == 1) || bit != (covered[f] == 1))
      out.push_back(fmt::format("face {}: covered flag or bit differs from the selection", f));
    if (covered[f]) area += q_.weight[f];
  }
  if (area != area_) out.push_back(fmt::format("A(X) {} in quanta, from the faces {}", area_, area));
  if (upto == Level::Covered) return out;
  if (boundary_ * q_.length_quantum != boundary_from_scratch())
    out.push_back(fmt::format("L(X) {} against {} from the edges", boundary(), boundary_from_scratch()));
  for (std::size_t j = 0; j < inst_.num_views(); ++j) {
    const ViewId v(static_cast<std::int32_t>(j));
    if (selected_[j]) continue;
    if (delta_boundary(v) != delta_boundary_from_scratch(v))
      out.push_back(fmt::format("view {}: boundary change {} against {} from the edges", j, delta_boundary(v),
                                delta_boundary_from_scratch(v)));
    if (upto != Level::Exact) continue;
    std::int64_t gain = 0;
    for (FaceId f : inst_.faces_of(v))
      if (!covered[f.index()]) gain += static_cast<std::int64_t>(q_.weight[f.index()]);
    if (gain != gain_[j])
      out.push_back(fmt::format("view {}: area gain {} against {} from the faces", j, gain_[j], gain));
  }
  return out;
}

double BoundaryCover::boundary() const {
  require(Level::Boundary, "boundary()");
  return boundary_ * q_.length_quantum;
}

double BoundaryCover::delta_area(ViewId v) { return exact_gain(v.index()) * q_.area_quantum; }

double BoundaryCover::delta_boundary(ViewId v) const {
  require(Level::Boundary, "delta_boundary()");
  return static_cast<double>(d_bnd_[v.index()]) * q_.length_quantum;
}

void BoundaryCover::update_open_words() {
  if (open_epoch_ == cover_epoch_) return;
  std::erase_if(open_words_, [&](std::int32_t k) { return covered_bits_[k] == ~std::uint64_t{0}; });
  open_epoch_ = cover_epoch_;
}

void BoundaryCover::refresh() {
  // Only edges with an uncovered face contribute to a view's boundary gain,
  // and every boundary edge has one, except a covered mesh-boundary edge: so
  // the edges around the uncovered faces, and the mesh-boundary edges, are
  // all there is to visit (few, once most of the surface is covered).
  stale_ = false;
  std::fill(d_bnd_.begin(), d_bnd_.end(), 0);
  boundary_ = 0;
  const std::int32_t stamp = ++stamp_;
  auto visit = [&](std::size_t e) {
    if (edge_mark_[e] == stamp) return;
    edge_mark_[e] = stamp;
    apply_edge(e, 1.0);
    int c = 0;
    for (FaceId g : inst_.faces_of_edge(EdgeId(static_cast<std::int32_t>(e)))) c += covered_[g.index()];
    if (on_boundary(e, c)) boundary_ += q_.length[e];
  };
  update_open_words();
  for (auto k : open_words_)
    for (std::uint64_t x = ~covered_bits_[k]; x != 0; x &= x - 1) {
      FaceId f(
          static_cast<std::int32_t>(static_cast<std::size_t>(k) * 64 + static_cast<std::size_t>(std::countr_zero(x))));
      for (EdgeId e : inst_.edges_of(f)) visit(e.index());
    }
  for (auto e : rim_edges_) visit(static_cast<std::size_t>(e));
}

void BoundaryCover::select_lazy(ViewId v) {
  if (selected_[v.index()]) return;
  selected_[v.index()] = 1;
  order_.push_back(v);
  for (FaceId f : inst_.faces_of(v)) {
    if (covered_[f.index()]) continue;
    covered_[f.index()] = 1;
    covered_bits_[f.index() / 64] |= std::uint64_t{1} << (f.index() % 64);
    area_ += q_.weight[f.index()];
  }
  ++epoch_;
  ++cover_epoch_;
  stale_ = true;
  bounds_ = true;
  check_after("select_lazy");
}

void BoundaryCover::select(ViewId v) {
  if (selected_[v.index()]) return;
  recompute(Level::Boundary);
  area_ += exact_gain(v.index());
  boundary_ += static_cast<double>(d_bnd_[v.index()]);
  selected_[v.index()] = 1;
  order_.push_back(v);
  // The newly covered faces, flagged 2 while the selection is applied: from
  // the view's bitset over the words that still hold an uncovered face
  // (no branch per face on whether it is covered), else from its list.
  new_faces_.clear();
  if (use_bits_) {
    update_open_words();
    const std::uint64_t* vb = &view_bits_[v.index() * words_];
    for (auto k : open_words_)
      for (std::uint64_t x = vb[k] & ~covered_bits_[k]; x != 0; x &= x - 1) {
        const std::size_t f = static_cast<std::size_t>(k) * 64 + static_cast<std::size_t>(std::countr_zero(x));
        covered_[f] = 2;
        new_faces_.push_back(static_cast<std::int32_t>(f));
      }
  } else {
    inst_.visit_faces_of(v, [&](auto faces) {
      for (auto id : faces)
        if (covered_[index_of(id)] == 0) {
          covered_[index_of(id)] = 2;
          new_faces_.push_back(static_cast<std::int32_t>(index_of(id)));
        }
    });
  }
  // Every view's area gain loses the weight of the new faces it sees (exact
  // gains stay exact, upper bounds stay valid; each face-view pair once per
  // run, as in greedy's covering), and its boundary gain moves by the change
  // of every edge around them (cover_faces), in one pass over the new faces.
  // (Marking the gains stale instead and re-evaluating lazily from the
  // bitsets cost more on the knot: hundreds of re-evaluations over the
  // view bitsets a run.) A large selection (early in a run) splits the pass over
  // the cores, four chunks per core, each thread summing into its own arrays
  // (solvers/thread_sums.hpp): integer sums, the same for any split. Only
  // when the face-view pairs (estimated from the mean degree) outnumber the
  // passes over those arrays 8 to 1, as for greedy's covering.
  const std::size_t n = inst_.num_views();
  const double pairs = static_cast<double>(new_faces_.size()) * static_cast<double>(inst_.nnz()) /
                       static_cast<double>(std::max<std::size_t>(inst_.num_faces(), 1));
  std::size_t parts = 1;
  if (pairs >= kParallelPairs) {
    parts = static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency()));
    while (parts > 1 && pairs < 8.0 * static_cast<double>(2 * n * parts)) --parts;
  }
  if (parts > 1) {
    std::int64_t* const targets[] = {gain_.data(), d_bnd_.data()};
    split_.run(new_faces_.size(), 4 * parts, n, targets,
               [&](std::size_t a, std::size_t e, std::int64_t* acc) { cover_faces(a, e, acc, acc + n); });
  } else {
    cover_faces(0, new_faces_.size(), gain_.data(), d_bnd_.data());
  }
  // Non-manifold edges need the per-view scratch: serially, once each.
  if (has_nonmanifold_) {
    const std::int32_t stamp = ++stamp_;
    for (auto f : new_faces_)
      for (EdgeId e : inst_.edges_of(FaceId(f)))
        if (degree_[e.index()] > 2 && edge_mark_[e.index()] != stamp) {
          edge_mark_[e.index()] = stamp;
          apply_nonmanifold(e.index(), -1.0, false);
          apply_nonmanifold(e.index(), 1.0, true);
        }
  }
  for (auto f : new_faces_) {
    covered_[static_cast<std::size_t>(f)] = 1;
    covered_bits_[static_cast<std::size_t>(f) / 64] |= std::uint64_t{1} << (f % 64);
  }
  ++cover_epoch_;
  check_after("select");
}

double BoundaryCover::score_with(std::size_t j, double gain, double lambda) const {
  // lambda = 0: the greedy score (gain per cost), without the constant A so
  // that ties and rounding match Chvatal's greedy exactly. Otherwise eq. 3 in
  // quanta (the constant scale does not change the argmax). Non-decreasing in
  // the gain, so a stale (larger) gain gives an upper bound of the score.
  if (lambda == 0) return gain / inst_.view_cost[j];
  const double a = area_ + gain, l = boundary_ + static_cast<double>(d_bnd_[j]);
  const double s = l <= 0 ? a : lambda == 1 ? a / l : a / std::pow(l, lambda);
  return s / inst_.view_cost[j];
}

double BoundaryCover::score(ViewId v, double lambda) {
  require(Level::Boundary, "score()");
  return score_with(v.index(), exact_gain(v.index()), lambda);
}

ViewId BoundaryCover::nbv(double lambda) {
  require(Level::Boundary, "nbv()");
  const std::size_t n = inst_.num_views();
  const bool restrict = (lambda != 0 || overlap_at_zero_) && !order_.empty();
  // Where some gains are bounds (after select_lazy), lazy evaluation
  // (Minoux's accelerated greedy): area gains only shrink as coverage grows,
  // so each view's last exact gain bounds its score from above. Candidates
  // come off a max-heap ordered by (score, lowest id); a stale top is
  // re-evaluated and pushed back, a fresh top is the exact argmax, ties to
  // the lowest id, as a full scan would find.
  auto later = [](const Candidate& x, const Candidate& y) {
    return x.score < y.score || (x.score == y.score && x.view > y.view);
  };
  for (int pass = restrict ? 0 : 1; pass < 2; ++pass) {
    if (!bounds_) {
      // Every gain exact (no lazy selection since the reset): one scan, the
      // first best kept, so ties go to the lowest id as from the heap. On
      // OR-Library's rail507 (63 009 columns) rebuilding the heap at every
      // step took most of a run.
      std::size_t best = n;
      double top = 0;
      for (std::size_t j = 0; j < n; ++j) {
        if (selected_[j] || gain_[j] <= 0 || (pass == 0 && !overlaps(j))) continue;
        const double sc = score_with(j, static_cast<double>(gain_[j]), lambda);
        if (best == n || sc > top) {
          top = sc;
          best = j;
        }
      }
      if (best < n) return ViewId(static_cast<std::int32_t>(best));
      continue;
    }
    heap_.clear();
    for (std::size_t j = 0; j < n; ++j) {
      if (selected_[j] || !(gain_[j] > 0) || (pass == 0 && !overlaps(j))) continue;
      heap_.push_back({score_with(j, static_cast<double>(gain_[j]), lambda), static_cast<std::int32_t>(j)});
    }
    std::make_heap(heap_.begin(), heap_.end(), later);
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), later);
      const Candidate top = heap_.back();
      heap_.pop_back();
      const auto j = static_cast<std::size_t>(top.view);
      if (fresh_[j] == epoch_) return ViewId(top.view);
      const double g = exact_gain(j);
      if (!(g > 0)) continue;
      heap_.push_back({score_with(j, g, lambda), top.view});
      std::push_heap(heap_.begin(), heap_.end(), later);
    }
  }
  return ViewId(-1);
}

double BoundaryCover::boundary_from_scratch() const {
  double l = 0;
  for (std::size_t e = 0; e < inst_.num_edges(); ++e) {
    int c = 0;
    for (FaceId f : inst_.faces_of_edge(EdgeId(static_cast<std::int32_t>(e)))) c += covered_[f.index()] == 1;
    if (on_boundary(e, c)) l += q_.length[e];
  }
  return l * q_.length_quantum;
}

double BoundaryCover::delta_boundary_from_scratch(ViewId v) const {
  // Every edge around an uncovered face of v, its covered count before and
  // after adding v, straight from the boundary rule.
  std::vector<char> in_v(inst_.num_faces(), 0);
  for (FaceId f : inst_.faces_of(v)) in_v[f.index()] = 1;
  std::vector<char> seen(inst_.num_edges(), 0);
  double dl = 0;
  for (FaceId f : inst_.faces_of(v)) {
    if (covered_[f.index()] == 1) continue;
    for (EdgeId e : inst_.edges_of(f)) {
      if (seen[e.index()]) continue;
      seen[e.index()] = 1;
      int before = 0, after = 0;
      for (FaceId g : inst_.faces_of_edge(e)) {
        before += covered_[g.index()] == 1;
        after += covered_[g.index()] == 1 || in_v[g.index()];
      }
      dl += q_.length[e.index()] *
            (static_cast<int>(on_boundary(e.index(), after)) - static_cast<int>(on_boundary(e.index(), before)));
    }
  }
  return dl * q_.length_quantum;
}

}  // namespace vp
