#include "instance/formats.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/memory.hpp"
#include "core/text_reader.hpp"

namespace vp {

namespace {
constexpr const char* kMagic = "vpbench-instance";
constexpr int kVersion = 1;
constexpr std::int64_t kMaxCount = std::numeric_limits<std::int32_t>::max();

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

// Counts promised by a header can be checked against the file size before any
// allocation: every nonzero takes at least two bytes of text.
void check_plausible(TextReader& r, std::size_t text_size, std::int64_t items, const char* what) {
  if (items > static_cast<std::int64_t>(text_size))
    r.fail(fmt::format("{} count {} cannot fit in a file of {} bytes", what, items, text_size));
}
}  // namespace

InstanceFormat parse_instance_format(const std::string& s) {
  if (s == "auto") return InstanceFormat::Auto;
  if (s == "vpi") return InstanceFormat::Vpi;
  if (s == "vpb") return InstanceFormat::Vpb;
  if (s == "orlib" || s == "scp") return InstanceFormat::OrlibScp;
  if (s == "rail") return InstanceFormat::OrlibRail;
  throw InputError("", "", fmt::format("unknown instance format '{}' (auto, vpi, vpb, orlib, rail)", s));
}

namespace {
Instance parse_instance(std::string_view text, const std::string& path, InstanceFormat format) {
  switch (format) {
    case InstanceFormat::Vpi:
      return parse_vpi(text, path);
    case InstanceFormat::Vpb:
      return parse_vpb(text, path);
    case InstanceFormat::OrlibRail:
      return parse_orlib_rail(text, path);
    default:
      return parse_orlib_scp(text, path);
  }
}
}  // namespace

Instance read_instance(const std::string& path, InstanceFormat format) {
  const FileBytes file(path);
  const std::string_view text = file.view();
  if (format == InstanceFormat::Auto) {
    std::string base = std::filesystem::path(path).filename().string();
    if (text.rfind(kMagic, 0) == 0)
      format = InstanceFormat::Vpi;
    else if (text.starts_with(kBinaryMagic))
      format = InstanceFormat::Vpb;
    else if (base.rfind("rail", 0) == 0)
      format = InstanceFormat::OrlibRail;
    else
      format = InstanceFormat::OrlibScp;
  }
  Instance inst;
  try {
    inst = parse_instance(text, path, format);
  } catch (const InputError&) {
    file.check_unchanged();  // a parse error caused by the file shrinking says so
    throw;
  }
  file.check_unchanged();
  if (inst.name.empty()) {
    std::string stem = std::filesystem::path(path).filename().string();
    for (const char* ext : {".gz", ".txt", ".vpi", ".vpb", ".scp"})
      if (stem.size() > std::strlen(ext) && stem.ends_with(ext)) stem.resize(stem.size() - std::strlen(ext));
    inst.name = stem;
  }
  return inst;
}

void admit_instance_memory(double views, double faces, double nnz, double edges, double vertices,
                           const std::string& file, const std::string& position) {
  // Both CSR directions and their 16-bit copies (4 + 4 + 2 + 2 bytes a
  // nonzero), per face weight, triangle, geometry and adjacency (~64 bytes),
  // per edge ~24, per vertex 24, per view ~96.
  admit_memory(12.0 * nnz + 64.0 * faces + 24.0 * (edges + vertices) + 96.0 * views,
               fmt::format("an instance of {} views, {} faces and {} nonzeros", views, faces, nnz), file, position);
}

// ---------------------------------------------------------------- native ----

std::string vpi_text(const Instance& inst) {
  std::ostringstream s;
  write_vpi_to(inst, s);
  return s.str();
}

void write_vpi_to(const Instance& inst, std::ostream& s) {
  fmt::print(s, "{} {}\n", kMagic, kVersion);
  fmt::print(s, "name {}\n", one_line(inst.name));
  for (const auto& [k, v] : inst.meta) fmt::print(s, "meta {} {}\n", one_line(k), one_line(v));
  fmt::print(s, "counts {} {} {} {} {}\n", inst.num_views(), inst.num_faces(), inst.nnz(), inst.num_edges(),
             inst.mesh.vertices.size());
  if (inst.camera) {
    const Camera& c = *inst.camera;
    fmt::print(s, "camera {} {} {} {} {} {} {}\n", c.hfov_deg, c.vfov_deg, c.near, c.far, c.incidence_deg, c.width,
               c.height);
  } else {
    fmt::print(s, "camera none\n");
  }
  fmt::print(s, "views {}\n", inst.has_geometry() ? "posed" : "unposed");
  for (std::size_t j = 0; j < inst.num_views(); ++j) {
    if (inst.has_geometry()) {
      const View& v = inst.views[j];
      fmt::print(s, "{} {} {} {} {} {} {} {} {} {}\n", inst.view_cost[j], v.position.x(), v.position.y(),
                 v.position.z(), v.direction.x(), v.direction.y(), v.direction.z(), v.up.x(), v.up.y(), v.up.z());
    } else {
      fmt::print(s, "{}\n", inst.view_cost[j]);
    }
  }
  fmt::print(s, "faces\n");
  for (double w : inst.face_weight) fmt::print(s, "{}\n", w);
  fmt::print(s, "sets\n");
  for (std::size_t j = 0; j < inst.num_views(); ++j) {
    auto fs = inst.faces_of(ViewId(static_cast<std::int32_t>(j)));
    fmt::memory_buffer b;
    fmt::format_to(std::back_inserter(b), "{}", fs.size());
    for (FaceId f : fs) fmt::format_to(std::back_inserter(b), " {}", f.value());
    b.push_back('\n');
    s.write(b.data(), static_cast<std::streamsize>(b.size()));
  }
  fmt::print(s, "edges\n");
  for (std::size_t e = 0; e < inst.num_edges(); ++e) {
    auto fs = inst.faces_of_edge(EdgeId(static_cast<std::int32_t>(e)));
    fmt::print(s, "{} {}", inst.edge_length[e], fs.size());
    for (FaceId f : fs) fmt::print(s, " {}", f.value());
    s << '\n';
  }
  fmt::print(s, "vertices\n");
  for (const auto& v : inst.mesh.vertices) fmt::print(s, "{} {} {}\n", v.x(), v.y(), v.z());
  fmt::print(s, "triangles {}\n", inst.has_mesh() ? "yes" : "no");
  if (inst.has_mesh())
    for (const auto& t : inst.mesh.triangles) fmt::print(s, "{} {} {}\n", t[0], t[1], t[2]);
  fmt::print(s, "end\n");
}

void write_vpi(const Instance& inst, const std::string& path) {
  write_file_atomic(path, [&](std::ostream& out) { write_vpi_to(inst, out); });
}

namespace {

struct VpiCounts {
  std::int64_t views = 0, faces = 0, nnz = 0, edges = 0, vertices = 0;
};

// magic, version, name, meta lines and counts, with the memory they will take admitted.
VpiCounts read_vpi_header(TextReader& r, std::size_t text_size, Instance& inst) {
  auto magic = r.token("magic");
  if (magic != kMagic) r.fail(fmt::format("not a vpbench instance (expected '{}')", kMagic));
  auto version = r.integer("version");
  if (version != kVersion) r.fail(fmt::format("unsupported version {} (this vpbench reads {})", version, kVersion));
  r.expect("name");
  inst.name = r.rest_of_line();
  std::string_view key = r.token("'meta' or 'counts'");
  while (key == "meta") {
    std::string k(r.token("meta key"));
    inst.meta.emplace_back(k, r.rest_of_line());
    key = r.token("'meta' or 'counts'");
  }
  if (key != "counts") r.fail(fmt::format("expected 'counts', got '{}'", key));
  VpiCounts c;
  c.views = r.integer("view count", 0, kMaxCount);
  c.faces = r.integer("face count", 0, kMaxCount);
  c.nnz = r.integer("nonzero count", 0, std::numeric_limits<std::int64_t>::max());
  c.edges = r.integer("edge count", 0, kMaxCount);
  c.vertices = r.integer("vertex count", 0, kMaxCount);
  check_plausible(r, text_size, c.views + c.faces + c.edges + c.vertices, "item");
  check_plausible(r, text_size, c.nnz, "nonzero");
  admit_instance_memory(c.views, c.faces, c.nnz, c.edges, c.vertices, r.file(), fmt::format("line {}", r.line()));
  return c;
}

void read_vpi_camera(TextReader& r, const std::string& source, Instance& inst) {
  r.expect("camera");
  auto first = r.token("camera hfov or 'none'");
  if (first == "none") return;
  Camera c;
  double h = 0;
  auto [p, ec] = std::from_chars(first.data(), first.data() + first.size(), h);
  if (ec != std::errc() || p != first.data() + first.size() || !std::isfinite(h))
    r.fail(fmt::format("expected camera hfov or 'none', got '{}'", first));
  c.hfov_deg = h;
  c.vfov_deg = r.real("camera vfov");
  c.near = r.real("camera near");
  c.far = r.real("camera far");
  c.incidence_deg = r.real("camera incidence");
  c.width = static_cast<int>(r.integer("camera width", 1, 16384));
  c.height = static_cast<int>(r.integer("camera height", 1, 16384));
  try {
    c.validate(source);
  } catch (const InputError& e) {
    r.fail(e.reason());
  }
  inst.camera = c;
}

void read_vpi_views(TextReader& r, std::int64_t n, Instance& inst) {
  r.expect("views");
  auto posed = r.token("'posed' or 'unposed'");
  if (posed != "posed" && posed != "unposed") r.fail(fmt::format("expected 'posed' or 'unposed', got '{}'", posed));
  inst.view_cost.resize(n);
  if (posed == "posed") inst.views.resize(n);
  for (std::int64_t j = 0; j < n; ++j) {
    inst.view_cost[j] = r.real("view cost");
    if (!(inst.view_cost[j] > 0)) r.fail(fmt::format("view {} cost {} must be > 0", j, inst.view_cost[j]));
    if (posed != "posed") continue;
    View& v = inst.views[j];
    v.cost = inst.view_cost[j];
    for (int k = 0; k < 3; ++k) v.position[k] = r.real("view position");
    for (int k = 0; k < 3; ++k) v.direction[k] = r.real("view direction");
    for (int k = 0; k < 3; ++k) v.up[k] = r.real("view up");
    if (v.direction.norm() < 1e-12) r.fail(fmt::format("view {} has a zero direction", j));
  }
}

void read_vpi_faces_and_sets(TextReader& r, const VpiCounts& c, Instance& inst) {
  r.expect("faces");
  inst.face_weight.resize(c.faces);
  for (std::int64_t i = 0; i < c.faces; ++i) {
    inst.face_weight[i] = r.real("face weight");
    if (inst.face_weight[i] < 0) r.fail(fmt::format("face {} weight {} must be >= 0", i, inst.face_weight[i]));
  }
  r.expect("sets");
  inst.set_offsets.assign(1, 0);
  inst.set_faces.reserve(static_cast<std::size_t>(c.nnz));
  for (std::int64_t j = 0; j < c.views; ++j) {
    auto k = r.integer("set size", 0, c.faces);
    if (static_cast<std::int64_t>(inst.set_faces.size()) + k > c.nnz)
      r.fail(fmt::format("view {}: more nonzeros than the {} declared in 'counts'", j, c.nnz));
    std::int32_t prev = -1;
    for (std::int64_t q = 0; q < k; ++q) {
      auto f = static_cast<std::int32_t>(r.integer("face id", 0, c.faces - 1));
      if (f <= prev) r.fail(fmt::format("view {}: face ids must be strictly increasing ({} after {})", j, f, prev));
      prev = f;
      inst.set_faces.push_back(FaceId(f));
    }
    inst.set_offsets.push_back(static_cast<std::int64_t>(inst.set_faces.size()));
  }
  if (static_cast<std::int64_t>(inst.set_faces.size()) != c.nnz)
    r.fail(fmt::format("sets hold {} nonzeros, 'counts' declared {}", inst.set_faces.size(), c.nnz));
}

void read_vpi_edges(TextReader& r, const VpiCounts& c, Instance& inst) {
  r.expect("edges");
  inst.edge_length.resize(c.edges);
  inst.edge_offsets.assign(1, 0);
  for (std::int64_t e = 0; e < c.edges; ++e) {
    inst.edge_length[e] = r.real("edge length");
    if (inst.edge_length[e] < 0) r.fail("edge length must be >= 0");
    auto k = r.integer("edge face count", 1, c.faces);
    std::int32_t prev = -1;
    for (std::int64_t q = 0; q < k; ++q) {
      auto f = static_cast<std::int32_t>(r.integer("face id", 0, c.faces - 1));
      if (f <= prev) r.fail(fmt::format("edge {}: face ids must be strictly increasing", e));
      prev = f;
      inst.edge_faces.push_back(FaceId(f));
    }
    inst.edge_offsets.push_back(static_cast<std::int64_t>(inst.edge_faces.size()));
  }
}

void read_vpi_mesh(TextReader& r, const VpiCounts& c, Instance& inst) {
  r.expect("vertices");
  inst.mesh.vertices.resize(c.vertices);
  for (std::int64_t v = 0; v < c.vertices; ++v)
    for (int k = 0; k < 3; ++k) inst.mesh.vertices[v][k] = r.real("vertex coordinate");
  r.expect("triangles");
  auto has_tris = r.token("'yes' or 'no'");
  if (has_tris != "yes" && has_tris != "no") r.fail(fmt::format("expected 'yes' or 'no', got '{}'", has_tris));
  if (has_tris == "no") return;
  if (c.vertices == 0) r.fail("triangles given but no vertices");
  inst.mesh.triangles.resize(c.faces);
  for (std::int64_t f = 0; f < c.faces; ++f)
    for (int k = 0; k < 3; ++k)
      inst.mesh.triangles[f][k] = static_cast<std::int32_t>(r.integer("vertex index", 0, c.vertices - 1));
}

}  // namespace

// The sections of docs/formats.md's native format, in their order.
Instance parse_vpi(std::string_view text, const std::string& source) {
  TextReader r(text, source);
  Instance inst;
  const VpiCounts c = read_vpi_header(r, text.size(), inst);
  read_vpi_camera(r, source, inst);
  read_vpi_views(r, c.views, inst);
  read_vpi_faces_and_sets(r, c, inst);
  read_vpi_edges(r, c, inst);
  read_vpi_mesh(r, c, inst);
  r.expect("end");
  if (!r.at_end()) r.fail("unexpected content after 'end'");
  inst.finalize(source);
  return inst;
}

// ------------------------------------------------------------- OR-Library ----

namespace {
Instance from_rows(std::vector<std::vector<std::int32_t>>& cols_of_row, std::vector<double> costs) {
  // Rows are elements (faces), columns are sets (views): transpose to CSR by view.
  Instance inst;
  const std::size_t m = cols_of_row.size(), n = costs.size();
  inst.view_cost = std::move(costs);
  inst.face_weight.assign(m, 1.0);
  std::vector<std::int64_t> count(n + 1, 0);
  for (const auto& row : cols_of_row)
    for (auto j : row) ++count[j + 1];
  for (std::size_t j = 0; j < n; ++j) count[j + 1] += count[j];
  inst.set_offsets = count;
  inst.set_faces.resize(count[n]);
  std::vector<std::int64_t> next(count.begin(), count.end() - 1);
  for (std::size_t i = 0; i < m; ++i)
    for (auto j : cols_of_row[i]) inst.set_faces[next[j]++] = FaceId(static_cast<std::int32_t>(i));
  return inst;
}

// The end of both OR-Library readers: nothing may follow the last `unit`
// (row or column); the instance from its rows, marked with its format.
Instance orlib_instance(TextReader& r, const char* unit, std::vector<std::vector<std::int32_t>>& rows,
                        std::vector<double> costs, const char* format, const std::string& source) {
  if (!r.at_end()) r.fail(fmt::format("unexpected content after the last {}", unit));
  Instance inst = from_rows(rows, std::move(costs));
  inst.meta.emplace_back("source_format", format);
  inst.finalize(source);
  return inst;
}
}  // namespace

namespace {

// One list of an OR-Library file: its size, then that many distinct 1-based
// indices in [1, hi] (seen[x] == list marks x as listed already), each
// handed to add 0-based.
struct ListNames {
  const char* list;        // "row": what the list belongs to
  const char* item;        // "column": what it lists
  const char* size_what;   // "row size"
  const char* index_what;  // "column index"
};
template <class Add>
void read_index_list(TextReader& r, std::int64_t list, std::int64_t hi, ListNames names,
                     std::vector<std::int64_t>& seen, Add&& add) {
  const auto k = r.integer(names.size_what, 0, hi);
  for (std::int64_t q = 0; q < k; ++q) {
    const auto x = r.integer(names.index_what, 1, hi) - 1;
    if (seen[x] == list) r.fail(fmt::format("{} {} lists {} {} twice", names.list, list + 1, names.item, x + 1));
    seen[x] = list;
    add(x);
  }
}

// The first line of both OR-Library formats, m rows and n columns, with the
// memory they will take admitted.
std::pair<std::int64_t, std::int64_t> read_orlib_counts(TextReader& r, std::size_t text_size) {
  const auto m = r.integer("row count m", 1, kMaxCount);
  const auto n = r.integer("column count n", 1, kMaxCount);
  check_plausible(r, text_size, m + n, "row + column");
  // Rows as vectors while reading, then both CSR directions and their 16-bit
  // copies (16 bytes a nonzero): at most one nonzero per two bytes of the file.
  admit_memory(64.0 * static_cast<double>(m + n) + 16.0 * static_cast<double>(text_size) / 2.0,
               fmt::format("a set-cover instance of {} rows and {} columns", m, n), r.file(), "line 1");
  return {m, n};
}

}  // namespace

Instance parse_orlib_scp(std::string_view text, const std::string& source) {
  TextReader r(text, source);
  const auto [m, n] = read_orlib_counts(r, text.size());
  std::vector<double> costs(n);
  for (std::int64_t j = 0; j < n; ++j) {
    costs[j] = r.real("column cost");
    if (!(costs[j] > 0)) r.fail(fmt::format("column {} cost {} must be > 0", j + 1, costs[j]));
  }
  std::vector<std::vector<std::int32_t>> rows(m);
  std::vector<std::int64_t> seen(n, -1);
  for (std::int64_t i = 0; i < m; ++i)
    read_index_list(r, i, n, {"row", "column", "row size", "column index"}, seen,
                    [&](std::int64_t j) { rows[i].push_back(static_cast<std::int32_t>(j)); });
  return orlib_instance(r, "row", rows, std::move(costs), "orlib-scp", source);
}

Instance parse_orlib_rail(std::string_view text, const std::string& source) {
  TextReader r(text, source);
  const auto [m, n] = read_orlib_counts(r, text.size());
  std::vector<double> costs(n);
  std::vector<std::vector<std::int32_t>> rows(m);
  std::vector<std::int64_t> seen(m, -1);
  for (std::int64_t j = 0; j < n; ++j) {
    costs[j] = r.real("column cost");
    if (!(costs[j] > 0)) r.fail(fmt::format("column {} cost {} must be > 0", j + 1, costs[j]));
    read_index_list(r, j, m, {"column", "row", "column size", "row index"}, seen,
                    [&](std::int64_t i) { rows[i].push_back(static_cast<std::int32_t>(j)); });
  }
  return orlib_instance(r, "column", rows, std::move(costs), "orlib-rail", source);
}

std::vector<std::string> write_orlib_scp(const Instance& inst, const std::string& path) {
  std::vector<std::string> warnings;
  for (std::size_t j = 0; j < inst.num_views(); ++j)
    if (inst.view_cost[j] != std::floor(inst.view_cost[j]))
      throw InputError(path, "",
                       fmt::format("OR-Library scp needs integer costs; view {} costs {}", j, inst.view_cost[j]));
  bool unit = std::all_of(inst.face_weight.begin(), inst.face_weight.end(), [](double w) { return w == 1.0; });
  if (!unit)
    warnings.push_back("face weights (areas) are not representable in scp and were dropped (all rows weigh 1)");
  if (inst.num_edges() > 0) warnings.push_back("face adjacency (edges) dropped");
  if (inst.has_geometry()) warnings.push_back("view poses, camera and mesh dropped");
  write_file_atomic(path, [&](std::ostream& out) {
    fmt::print(out, " {} {}\n", inst.num_faces(), inst.num_views());
    for (std::size_t j = 0; j < inst.num_views(); ++j)
      fmt::print(out, " {}{}", static_cast<long long>(inst.view_cost[j]),
                 (j % 12 == 11 || j + 1 == inst.num_views()) ? "\n" : "");
    for (std::size_t i = 0; i < inst.num_faces(); ++i) {
      auto vs = inst.views_of(FaceId(static_cast<std::int32_t>(i)));
      fmt::print(out, " {}\n", vs.size());
      for (std::size_t q = 0; q < vs.size(); ++q)
        fmt::print(out, " {}{}", vs[q].value() + 1, (q % 12 == 11 || q + 1 == vs.size()) ? "\n" : "");
    }
  });
  return warnings;
}

}  // namespace vp
