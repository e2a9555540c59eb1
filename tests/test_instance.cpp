#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>
#include <zlib.h>

#include <cstring>
#include <memory>
#include <random>

#include "core/error.hpp"
#include "core/io.hpp"
#include "instance/formats.hpp"
#include "solution/solution.hpp"
#include "mesh/scenes.hpp"
#include "small_knot.hpp"
#include "test_util.hpp"

namespace vp {
namespace {

Instance small_extracted() {
  Instance inst = test::small_knot("sphere:40");
  inst.name = "knot-small";
  inst.meta.emplace_back("source", "scene:knot detail=0.4");
  return inst;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

// finalize builds face -> views block by block of faces, in parallel
// (Instance::transpose_sets): on an instance of many blocks, with faces no
// view sees and views that see nothing, every face's list must be the views
// that see it, in increasing order, in both the 32- and the 16-bit copy.
TEST(Instance, TransposeIsTheDefinitionAcrossFaceBlocks) {
  std::mt19937 rng(11);
  constexpr int kViews = 300, kFaces = 40000;
  Instance inst;
  std::vector<std::vector<ViewId>> expected(kFaces);
  for (int j = 0; j < kViews; ++j) {
    inst.view_cost.push_back(1.0);
    if (j % 37 != 5)
      for (int f = 0; f < kFaces; ++f)
        if (f % 1000 != 999 && rng() % 10 < 3) {
          inst.set_faces.push_back(FaceId(f));
          expected[f].push_back(ViewId(j));
        }
    inst.set_offsets.push_back(static_cast<std::int64_t>(inst.set_faces.size()));
  }
  inst.face_weight.assign(kFaces, 1.0);
  ASSERT_GT(inst.nnz(), std::size_t{20} << 17);  // twenty face blocks and more
  inst.finalize("random");
  for (int f = 0; f < kFaces; ++f) {
    const auto views = inst.views_of(FaceId(f));
    ASSERT_EQ(std::vector<ViewId>(views.begin(), views.end()), expected[f]) << "face " << f;
    const std::vector<ViewId> narrow = inst.visit_views_of(FaceId(f), [](auto ids) {
      std::vector<ViewId> out;
      for (auto id : ids) out.push_back(ViewId(static_cast<std::int32_t>(index_of(id))));
      return out;
    });
    ASSERT_EQ(narrow, expected[f]) << "face " << f;
    ASSERT_EQ(inst.coverable(FaceId(f)), f % 1000 != 999);
  }
}

// Fnv1a::u64 folds the zero high bytes of a value into one multiplication:
// the digest must be that of the eight little-endian bytes, whatever the
// number of significant bytes (0, every power of 256, all bits set, random).
TEST(Fingerprint, WholeValuesHashAsTheirEightBytes) {
  std::vector<std::uint64_t> values{0, 1, 255, std::uint64_t{1} << 63, ~std::uint64_t{0}};
  for (int bits = 8; bits < 64; bits += 8)
    for (std::uint64_t v : {std::uint64_t{1} << (bits - 1), std::uint64_t{1} << bits, (std::uint64_t{1} << bits) - 1})
      values.push_back(v);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 1000; ++i) values.push_back(rng() >> (rng() % 64));
  Fnv1a whole, bytes;
  for (std::uint64_t v : values) {
    whole.u64(v);
    unsigned char le[8];
    for (int k = 0; k < 8; ++k) le[k] = static_cast<unsigned char>(v >> (8 * k));
    bytes.bytes(le, sizeof le);
    ASSERT_EQ(whole.digest(), bytes.digest()) << v;
  }
}

TEST(NativeFormat, ExactRoundTrip) {
  auto dir = test::temp_dir();
  Instance a = small_extracted();
  auto path = (dir / "k.vpi").string();
  write_vpi(a, path);
  Instance b = read_instance(path);
  EXPECT_EQ(a.fingerprint(), b.fingerprint());
  EXPECT_EQ(vpi_text(a), vpi_text(b));
  EXPECT_EQ(b.num_views(), 40u);
  EXPECT_EQ(b.face_weight, a.face_weight);  // doubles round-trip bit for bit
  ASSERT_TRUE(b.camera.has_value());
  EXPECT_EQ(b.views[3].position, a.views[3].position);
  EXPECT_EQ(b.mesh.triangles, a.mesh.triangles);
  EXPECT_EQ(b.meta_value("source"), "scene:knot detail=0.4");
}

// The binary format holds the same instance bit for bit, plain and gzip,
// posed (extracted) and unposed (OR-Library-like, no adjacency): the same
// fingerprint, the same text when written back.
TEST(BinaryFormat, RoundTripIsBitIdenticalPlainAndGzip) {
  auto dir = test::temp_dir();
  Instance posed = small_extracted();
  Instance unposed = parse_orlib_scp("3 4\n1 2 1 3\n2 1 2\n1 3\n3 1 3 4\n", "tiny.scp");
  unposed.name = "tiny";
  for (const Instance* a : {&posed, &unposed}) {
    for (const char* name : {"k.vpb", "k.vpb.gz"}) {
      const auto path = (dir / name).string();
      write_vpb(*a, path);
      Instance b = read_instance(path);
      EXPECT_EQ(b.fingerprint(), a->fingerprint()) << name;
      EXPECT_EQ(vpi_text(b), vpi_text(*a)) << name;
    }
  }
  // Smaller than the text: gaps as varints, one incidence direction.
  EXPECT_LT(vpb_bytes(posed).size() * 2, vpi_text(posed).size());
}

TEST(BinaryFormat, BadBytesNameFileAndByte) {
  Instance a = small_extracted();
  const std::string bytes = vpb_bytes(a);
  // Every prefix is an error naming the file and a byte, never a crash.
  for (std::size_t cut = 0; cut + 1 < bytes.size(); cut += std::max<std::size_t>(1, bytes.size() / 300)) {
    const std::string err = error_of([&] { parse_vpb(bytes.substr(0, cut), "t.vpb"); });
    EXPECT_NE(err.find("t.vpb:"), std::string::npos) << "cut at " << cut << ": " << err;
  }
  std::string bad = bytes;
  bad[0] = 'x';
  EXPECT_NE(error_of([&] { parse_vpb(bad, "t.vpb"); }).find("not a vpbench binary instance"), std::string::npos);
  bad = bytes;
  bad[9] ^= 0x55;  // a fingerprint byte (after the magic and the one-byte version)
  EXPECT_NE(error_of([&] { parse_vpb(bad, "t.vpb"); }).find("corrupt"), std::string::npos);
  EXPECT_NE(error_of([&] { parse_vpb(bytes + "x", "t.vpb"); }).find("after the last section"), std::string::npos);
}

TEST(OrlibFormat, RoundTripPlainAndGzip) {
  auto dir = test::temp_dir();
  test::write_text(dir / "tiny.txt", " 3 4\n 1 2 3 1\n 2 1 2\n 2 2 3\n 2 3 4\n");
  Instance a = read_instance((dir / "tiny.txt").string());
  EXPECT_EQ(a.num_faces(), 3u);
  EXPECT_EQ(a.num_views(), 4u);
  EXPECT_EQ(a.nnz(), 6u);
  EXPECT_DOUBLE_EQ(a.view_cost[2], 3.0);
  auto warnings = write_orlib_scp(a, (dir / "back.scp").string());
  EXPECT_TRUE(warnings.empty());
  Instance b = read_instance((dir / "back.scp").string(), InstanceFormat::OrlibScp);
  EXPECT_EQ(a.fingerprint(), b.fingerprint());
  // Native -> OR-Library -> native keeps the set system.
  write_vpi(a, (dir / "t.vpi").string());
  EXPECT_EQ(read_instance((dir / "t.vpi").string()).fingerprint(), a.fingerprint());
  // gzip, detected by content.
  gzFile gz = gzopen((dir / "tiny.txt.gz").c_str(), "wb");
  std::string text = " 3 4\n 1 2 3 1\n 2 1 2\n 2 2 3\n 2 3 4\n";
  gzwrite(gz, text.data(), static_cast<unsigned>(text.size()));
  gzclose(gz);
  EXPECT_EQ(read_instance((dir / "tiny.txt.gz").string()).fingerprint(), a.fingerprint());
  // rail format: by column.
  test::write_text(dir / "rail_tiny.txt", "3 4\n1 1 1\n1 2 1 2\n3 2 2 3\n1 1 3\n");
  Instance r = read_instance((dir / "rail_tiny.txt").string(), InstanceFormat::OrlibRail);
  EXPECT_EQ(r.num_views(), 4u);
  EXPECT_EQ(r.nnz(), 6u);
}

// --reproducible leaves out what happened to the execution: a solver child
// rerun after a stall (seen under ASan) must not make two files differ.
TEST(Solution, ReproducibleFilesLeaveOutExecutionWarnings) {
  Solution s;
  s.time_s = 10.9;
  s.extra["warnings"].push_back("CBC's process ended early (stalled) and was run once more");
  s.extra["nodes"] = 3;
  drop_measurements(s);
  EXPECT_EQ(s.time_s, 0);
  EXPECT_FALSE(s.extra.contains("warnings"));
  EXPECT_EQ(s.extra["nodes"], 3);
}

// Both OR-Library layouts read from the real files: scp (by row) and rail
// (by column), with the sizes their headers give.
TEST(OrlibFormat, ScpAndRailFromSharedData) {
  const std::string scp = test::shared_data() + "/orlib/scp41.txt", rail = test::shared_data() + "/orlib/rail507.txt";
  VP_REQUIRE_SHARED(scp);
  VP_REQUIRE_SHARED(rail);
  const Instance a = read_instance(scp);
  EXPECT_EQ(a.num_faces(), 200u);
  EXPECT_EQ(a.num_views(), 1000u);
  EXPECT_EQ(a.nnz(), 4009u);
  const Instance b = read_instance(rail);
  EXPECT_EQ(b.num_faces(), 507u);
  EXPECT_EQ(b.num_views(), 63009u);
}

TEST(Formats, MalformedFilesNameFileAndPosition) {
  auto dir = test::temp_dir();
  struct Case {
    const char* name;
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"trunc.txt", " 3 4\n 1 2 3 1\n 2 1", "line 3"},
      {"neg.txt", " -3 4\n", "line 1"},
      {"range.txt", " 2 2\n 1 1\n 1 3\n 1 1\n", "line 3"},
      {"text.txt", " 2 2\n 1 x\n", "line 2"},
      {"dup.txt", " 1 2\n 1 1\n 2 1 1\n", "twice"},
      {"empty.txt", "", "end of file"},
      {"bad.vpi", "vpbench-instance 7\n", "version"},
      {"counts.vpi", "vpbench-instance 1\nname x\ncounts 99999999 1 1 0 0\n", "cannot fit"},
  };
  for (const auto& c : cases) {
    auto path = (dir / c.name).string();
    test::write_text(dir / c.name, c.text);
    std::string err = error_of([&] { read_instance(path); });
    EXPECT_NE(err.find(path), std::string::npos) << c.name << ": " << err;
    EXPECT_NE(err.find(c.expect), std::string::npos) << c.name << ": " << err;
  }
  EXPECT_NE(error_of([&] { read_instance(dir.string()); }).find("directory"), std::string::npos);
  EXPECT_NE(error_of([&] { read_instance((dir / "nope").string()); }).find("no such file"), std::string::npos);
}

TEST(Formats, NativeParserRejectsEveryTruncation) {
  // Every prefix of a valid file is an error with a line number, never a crash.
  Instance a = small_extracted();
  a.mesh = {};  // keep the text small
  std::string text = vpi_text(a);
  for (std::size_t cut = 0; cut + 1 < text.size(); cut += std::max<std::size_t>(1, text.size() / 300)) {
    std::string err = error_of([&] { parse_vpi(text.substr(0, cut), "t.vpi"); });
    EXPECT_NE(err.find("t.vpi"), std::string::npos) << "cut at " << cut;
  }
}

TEST(Formats, FuzzFindingsAreRegressionTests) {
  // tests/fuzz: a JSON number out of double range made nlohmann throw
  // out_of_range, which escaped the view, solution and model readers.
  auto dir = test::temp_dir();
  test::write_text(dir / "v.json", "[{\"position\": [-888E888, 0, 0], \"direction\": [0, 0, 1]}]");
  EXPECT_NE(error_of([&] { read_view_file((dir / "v.json").string()); }).find("v.json"), std::string::npos);
  test::write_text(dir / "s.json", "{\"format\": 1e999}");
  EXPECT_NE(error_of([&] { read_solution((dir / "s.json").string()); }).find("s.json"), std::string::npos);
  // tests/fuzz (vpb): a string whose length equals the bytes left before its
  // own length varint was accepted, leaving the reader past the end, and the
  // next varint read beyond the buffer. The bytes sit in a buffer of exactly
  // their size, so that the sanitizer build sees any read past it.
  std::string head(kBinaryMagic);
  head += '\x01';                // version
  head += std::string(8, '\0');  // fingerprint
  const std::size_t rest = 40;   // the name's length varint (one byte) and 39 bytes
  head += static_cast<char>(rest);
  head += std::string(rest - 1, 'n');
  const auto exact = std::make_unique<char[]>(head.size());
  std::memcpy(exact.get(), head.data(), head.size());
  const std::string message = error_of([&] { parse_vpb(std::string_view(exact.get(), head.size()), "cut.vpb"); });
  EXPECT_NE(message.find("cut.vpb"), std::string::npos) << message;
  EXPECT_NE(message.find("name"), std::string::npos) << message;
}

// Another process truncating a mapped file: the pages past its new end read
// as zeros instead of ending the process with SIGBUS, and the reader learns
// that the file changed. A SIGBUS elsewhere still ends the process.
TEST(Formats, AFileTruncatedWhileMappedIsAnErrorNotACrash) {
  const auto path = (test::temp_dir() / "shrinks.bin").string();
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  test::write_text(path, std::string(5 * page, 'x'));
  const FileBytes bytes(path);
  ASSERT_EQ(::truncate(path.c_str(), 100), 0);
  const std::string_view v = bytes.view();
  EXPECT_EQ(v[50], 'x');
  EXPECT_EQ(v[3 * page + 1], '\0');
  EXPECT_EQ(v[4 * page], '\0');
  EXPECT_NE(error_of([&] { bytes.check_unchanged(); }).find("shrinks.bin: the file was truncated while it was read"),
            std::string::npos)
      << error_of([&] { bytes.check_unchanged(); });
  const FileBytes fresh(path);
  EXPECT_EQ(fresh.view().size(), 100u);
  EXPECT_EQ(error_of([&] { fresh.check_unchanged(); }), "<no error>");
  EXPECT_DEATH(::raise(SIGBUS), "");
}

TEST(Formats, WritesAreAtomic) {
  auto dir = test::temp_dir();
  Instance a = small_extracted();
  EXPECT_THROW(write_vpi(a, (dir / "no-such-dir" / "x.vpi").string()), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "no-such-dir"));
  a.view_cost[0] = 0.5;
  EXPECT_THROW(write_orlib_scp(a, (dir / "x.scp").string()), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.scp"));
  for (const auto& e : std::filesystem::directory_iterator(dir)) ADD_FAILURE() << "left behind: " << e.path();
}

}  // namespace
}  // namespace vp
