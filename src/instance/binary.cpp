// The binary instance format (docs/formats.md, "vpbench binary instance"):
// the text format's sections in the same order, numbers as little-endian
// IEEE doubles (bit for bit, so the fingerprint is the same in both formats)
// and LEB128 varints, face ids within a set or an edge as gaps from the
// previous id. Only the view -> faces direction is stored; the transpose is
// rebuilt by finalize. Written through gzip when the name ends in .gz; read
// through read_file, which inflates under the memory limit.
#include <fmt/format.h>
#include <zlib.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <string_view>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/memory.hpp"
#include "instance/formats.hpp"

namespace vp {

static_assert(std::endian::native == std::endian::little, "the binary format is written little-endian");

namespace {

constexpr std::uint64_t kBinaryVersion = 1;
constexpr std::uint64_t kMaxBinaryCount = 0x7fffffff;

class ByteWriter {
 public:
  void varint(std::uint64_t v) {
    while (v >= 0x80) {
      out_.push_back(static_cast<char>((v & 0x7f) | 0x80));
      v >>= 7;
    }
    out_.push_back(static_cast<char>(v));
  }
  void f64(double d) { raw(&d, 8); }
  void u8(std::uint8_t b) { out_.push_back(static_cast<char>(b)); }
  void str(const std::string& s) {
    varint(s.size());
    out_ += s;
  }
  // Strictly increasing ids as the first id, then each gap minus one.
  void ids(std::span<const FaceId> ids) {
    std::int64_t prev = -1;
    for (FaceId f : ids) {
      varint(static_cast<std::uint64_t>(f.value() - prev - 1));
      prev = f.value();
    }
  }
  void raw(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class ByteReader {
 public:
  static constexpr std::uint64_t kMaxBytes = std::uint64_t{1} << 62;
  ByteReader(std::string_view b, std::string source) : b_(b), source_(std::move(source)) {}
  [[noreturn]] void fail(const std::string& reason) const {
    throw InputError(source_, fmt::format("byte {}", pos_), reason);
  }
  std::size_t remaining() const { return b_.size() - pos_; }
  const std::string& source() const { return source_; }
  bool at_end() const { return pos_ >= b_.size(); }
  std::uint64_t varint(const char* what, std::uint64_t max) {
    std::uint64_t v = 0;
    for (int shift = 0;; shift += 7) {
      if (at_end()) fail(fmt::format("file ends inside the {}", what));
      if (shift > 63) fail(fmt::format("{}: varint longer than 64 bits", what));
      const auto byte = static_cast<std::uint8_t>(b_[pos_++]);
      v |= static_cast<std::uint64_t>(byte & 0x7f) << shift;
      if (!(byte & 0x80)) break;
    }
    if (v > max) fail(fmt::format("{} {} is above {}", what, v, max));
    return v;
  }
  double f64(const char* what) {
    if (remaining() < 8) fail(fmt::format("file ends inside the {}", what));
    double d;
    std::memcpy(&d, b_.data() + pos_, 8);
    if (!std::isfinite(d)) fail(fmt::format("{} is not finite", what));
    pos_ += 8;
    return d;
  }
  std::uint8_t flag(const char* what) {
    if (at_end()) fail(fmt::format("file ends before the {}", what));
    const auto v = static_cast<std::uint8_t>(b_[pos_++]);
    if (v > 1) fail(fmt::format("{}: expected 0 or 1, got {}", what, v));
    return v;
  }
  // The length is checked against what is left after its own varint (the
  // fuzz finding of docs/reliability.md: checked before it, a string could
  // run past the end by the varint's length).
  std::string str(const char* what) {
    const auto n = varint(what, kMaxBytes);
    if (n > remaining()) fail(fmt::format("file ends inside the {} ({} bytes, {} left)", what, n, remaining()));
    std::string s(b_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  std::string_view take(std::size_t n, const char* what) {
    if (remaining() < n) fail(fmt::format("file ends inside the {}", what));
    auto s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  // `count` strictly increasing ids below `limit`, gap-encoded, appended to
  // `out`. The hot loop of loading: where ten bytes remain, a varint is
  // decoded without checking for the end of the file at every byte.
  void ids(std::uint64_t count, std::int64_t limit, const std::string& where, std::vector<FaceId>& out) {
    const auto* begin = reinterpret_cast<const std::uint8_t*>(b_.data());
    const auto* end = begin + b_.size();
    const std::uint8_t* p = begin + pos_;
    std::int64_t prev = -1;
    for (std::uint64_t q = 0; q < count; ++q) {
      std::uint64_t gap = 0;
      if (end - p >= 10) {
        std::uint8_t byte = 0;
        int shift = 0;
        do {
          byte = *p++;
          gap |= static_cast<std::uint64_t>(byte & 0x7f) << shift;
          shift += 7;
        } while ((byte & 0x80) && shift < 70);
        pos_ = static_cast<std::size_t>(p - begin);
        if (byte & 0x80) fail("face id gap: varint longer than 64 bits");
        if (gap > static_cast<std::uint64_t>(limit)) fail(fmt::format("face id gap {} is above {}", gap, limit));
      } else {
        pos_ = static_cast<std::size_t>(p - begin);
        gap = varint("face id gap", static_cast<std::uint64_t>(limit));
        p = begin + pos_;
      }
      const std::int64_t f = prev + 1 + static_cast<std::int64_t>(gap);
      if (f >= limit) {
        pos_ = static_cast<std::size_t>(p - begin);
        fail(fmt::format("{}: face id {} out of range (there are {} faces)", where, f, limit));
      }
      out.push_back(FaceId(static_cast<std::int32_t>(f)));
      prev = f;
    }
    pos_ = static_cast<std::size_t>(p - begin);
  }

 private:
  std::string_view b_;
  std::string source_;
  std::size_t pos_ = 0;
};

struct Counts {
  std::uint64_t views = 0, faces = 0, nnz = 0, edges = 0, vertices = 0;
};

std::uint64_t fingerprint_bits(const std::string& hex) { return std::stoull(hex, nullptr, 16); }

void write_camera_and_views(ByteWriter& w, const Instance& inst) {
  w.u8(inst.camera ? 1 : 0);
  if (inst.camera) {
    const Camera& c = *inst.camera;
    for (double d : {c.hfov_deg, c.vfov_deg, c.near, c.far, c.incidence_deg}) w.f64(d);
    w.varint(static_cast<std::uint64_t>(c.width));
    w.varint(static_cast<std::uint64_t>(c.height));
  }
  w.u8(inst.has_geometry() ? 1 : 0);
  for (std::size_t j = 0; j < inst.num_views(); ++j) {
    w.f64(inst.view_cost[j]);
    if (!inst.has_geometry()) continue;
    const View& v = inst.views[j];
    for (const Vec3* p : {&v.position, &v.direction, &v.up})
      for (int k = 0; k < 3; ++k) w.f64((*p)[k]);
  }
}

void write_sets_edges_mesh(ByteWriter& w, const Instance& inst) {
  for (double a : inst.face_weight) w.f64(a);
  for (std::size_t j = 0; j < inst.num_views(); ++j) {
    const auto fs = inst.faces_of(ViewId(static_cast<std::int32_t>(j)));
    w.varint(fs.size());
    w.ids(fs);
  }
  for (std::size_t e = 0; e < inst.num_edges(); ++e) {
    const auto fs = inst.faces_of_edge(EdgeId(static_cast<std::int32_t>(e)));
    w.f64(inst.edge_length[e]);
    w.varint(fs.size());
    w.ids(fs);
  }
  for (const auto& v : inst.mesh.vertices)
    for (int k = 0; k < 3; ++k) w.f64(v[k]);
  w.u8(inst.has_mesh() ? 1 : 0);
  if (inst.has_mesh())
    for (const auto& t : inst.mesh.triangles)
      for (int k = 0; k < 3; ++k) w.varint(static_cast<std::uint64_t>(t[k]));
}

// Gzip (RFC 1952) of `bytes` at level 6, so that read_file's gzread inflates it.
std::string gzip(const std::string& bytes) {
  z_stream z{};
  if (deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("zlib: deflateInit2 failed");
  std::string out(deflateBound(&z, bytes.size()), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = static_cast<uInt>(bytes.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&z, Z_FINISH);
  const std::size_t n = z.total_out;
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("zlib: deflate did not finish");
  out.resize(n);
  return out;
}

Counts read_header(ByteReader& r, Instance& inst, std::uint64_t& fingerprint) {
  if (r.take(kBinaryMagic.size(), "magic") != kBinaryMagic) r.fail("not a vpbench binary instance");
  const auto version = r.varint("version", 1u << 20);
  if (version != kBinaryVersion)
    r.fail(fmt::format("unsupported binary version {} (this vpbench reads {})", version, kBinaryVersion));
  const auto fp = r.take(8, "fingerprint");
  std::memcpy(&fingerprint, fp.data(), 8);
  inst.name = r.str("name");
  const auto metas = r.varint("meta count", r.remaining());
  for (std::uint64_t k = 0; k < metas; ++k) {
    std::string key = r.str("meta key");
    inst.meta.emplace_back(std::move(key), r.str("meta value"));
  }
  Counts c;
  c.views = r.varint("view count", kMaxBinaryCount);
  c.faces = r.varint("face count", kMaxBinaryCount);
  c.nnz = r.varint("nonzero count", r.remaining());  // each nonzero takes a byte at least
  c.edges = r.varint("edge count", kMaxBinaryCount);
  c.vertices = r.varint("vertex count", kMaxBinaryCount);
  // 8 bytes a view cost, face weight and edge length, 24 a vertex, at least.
  if (8.0 * static_cast<double>(c.views + c.faces + c.edges) + 24.0 * static_cast<double>(c.vertices) >
      static_cast<double>(r.remaining()))
    r.fail(fmt::format("the counts ({} views, {} faces, {} edges, {} vertices) need more bytes than the {} left",
                       c.views, c.faces, c.edges, c.vertices, r.remaining()));
  admit_instance_memory(static_cast<double>(c.views), static_cast<double>(c.faces), static_cast<double>(c.nnz),
                        static_cast<double>(c.edges), static_cast<double>(c.vertices), r.source(), "header");
  return c;
}

void read_camera_and_views(ByteReader& r, const Counts& c, const std::string& source, Instance& inst) {
  if (r.flag("camera flag")) {
    Camera cam;
    cam.hfov_deg = r.f64("camera hfov");
    cam.vfov_deg = r.f64("camera vfov");
    cam.near = r.f64("camera near");
    cam.far = r.f64("camera far");
    cam.incidence_deg = r.f64("camera incidence");
    cam.width = static_cast<int>(r.varint("camera width", 16384));
    cam.height = static_cast<int>(r.varint("camera height", 16384));
    try {
      cam.validate(source);
    } catch (const InputError& e) {
      r.fail(e.reason());
    }
    inst.camera = cam;
  }
  const bool posed = r.flag("posed flag");
  inst.view_cost.resize(c.views);
  if (posed) inst.views.resize(c.views);
  for (std::size_t j = 0; j < c.views; ++j) {
    inst.view_cost[j] = r.f64("view cost");
    if (!(inst.view_cost[j] > 0)) r.fail(fmt::format("view {} cost {} must be > 0", j, inst.view_cost[j]));
    if (!posed) continue;
    View& v = inst.views[j];
    v.cost = inst.view_cost[j];
    for (Vec3* p : {&v.position, &v.direction, &v.up})
      for (int k = 0; k < 3; ++k) (*p)[k] = r.f64("view pose");
    if (v.direction.norm() < 1e-12) r.fail(fmt::format("view {} has a zero direction", j));
  }
}

void read_sets_edges_mesh(ByteReader& r, const Counts& c, Instance& inst) {
  inst.face_weight.resize(c.faces);
  for (std::size_t i = 0; i < c.faces; ++i) {
    inst.face_weight[i] = r.f64("face weight");
    if (inst.face_weight[i] < 0) r.fail(fmt::format("face {} weight {} must be >= 0", i, inst.face_weight[i]));
  }
  const auto faces = static_cast<std::int64_t>(c.faces);
  inst.set_faces.reserve(c.nnz);
  advise_huge_pages(inst.set_faces.data(), c.nnz * sizeof(FaceId));
  for (std::size_t j = 0; j < c.views; ++j) {
    const auto k = r.varint("set size", c.faces);
    if (inst.set_faces.size() + k > c.nnz) r.fail(fmt::format("view {}: more nonzeros than the {} declared", j, c.nnz));
    r.ids(k, faces, fmt::format("view {}", j), inst.set_faces);
    inst.set_offsets.push_back(static_cast<std::int64_t>(inst.set_faces.size()));
  }
  if (inst.set_faces.size() != c.nnz)
    r.fail(fmt::format("sets hold {} nonzeros, the header declared {}", inst.set_faces.size(), c.nnz));
  inst.edge_length.resize(c.edges);
  for (std::size_t e = 0; e < c.edges; ++e) {
    inst.edge_length[e] = r.f64("edge length");
    if (inst.edge_length[e] < 0) r.fail("edge length must be >= 0");
    const auto k = r.varint("edge face count", c.faces);
    if (k == 0) r.fail(fmt::format("edge {} has no face", e));
    r.ids(k, faces, fmt::format("edge {}", e), inst.edge_faces);
    inst.edge_offsets.push_back(static_cast<std::int64_t>(inst.edge_faces.size()));
  }
  inst.mesh.vertices.resize(c.vertices);
  for (auto& v : inst.mesh.vertices)
    for (int k = 0; k < 3; ++k) v[k] = r.f64("vertex coordinate");
  if (!r.flag("triangles flag")) return;
  if (c.vertices == 0) r.fail("triangles given but no vertices");
  inst.mesh.triangles.resize(c.faces);
  for (auto& t : inst.mesh.triangles)
    for (int k = 0; k < 3; ++k) t[k] = static_cast<std::int32_t>(r.varint("vertex index", c.vertices - 1));
}

}  // namespace

std::string vpb_bytes(const Instance& inst) {
  ByteWriter w;
  w.raw(kBinaryMagic.data(), kBinaryMagic.size());
  w.varint(kBinaryVersion);
  const std::uint64_t fp = fingerprint_bits(inst.fingerprint());
  w.raw(&fp, 8);
  w.str(inst.name);
  w.varint(inst.meta.size());
  for (const auto& [k, v] : inst.meta) {
    w.str(k);
    w.str(v);
  }
  for (std::size_t n : {inst.num_views(), inst.num_faces(), inst.nnz(), inst.num_edges(), inst.mesh.vertices.size()})
    w.varint(n);
  write_camera_and_views(w, inst);
  write_sets_edges_mesh(w, inst);
  return std::move(w.bytes());
}

void write_vpb(const Instance& inst, const std::string& path) {
  std::string bytes = vpb_bytes(inst);
  if (path.ends_with(".gz")) bytes = gzip(bytes);
  write_file_atomic(path,
                    [&](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

Instance parse_vpb(std::string_view bytes, const std::string& source) {
  ByteReader r(bytes, source);
  Instance inst;
  std::uint64_t fingerprint = 0;
  const Counts c = read_header(r, inst, fingerprint);
  read_camera_and_views(r, c, source, inst);
  read_sets_edges_mesh(r, c, inst);
  if (!r.at_end()) r.fail("unexpected bytes after the last section");
  inst.finalize(source);
  if (fingerprint_bits(inst.fingerprint()) != fingerprint)
    throw InputError(source, "header",
                     fmt::format("the header's fingerprint {:016x} is not the content's {}: the file is corrupt",
                                 fingerprint, inst.fingerprint()));
  return inst;
}

}  // namespace vp
