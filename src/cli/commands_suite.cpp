// `vpbench suite`: the view-planning instance suite (bench/suite/suite.json,
// a campaign file whose instances are the suite) built reproducibly, and its
// reference values (bench/suite/REFERENCE.tsv) derived from campaign results.
#include <fmt/format.h>

#include <filesystem>
#include <map>

#include "campaign/campaign.hpp"
#include "campaign/records.hpp"
#include "campaign/reference.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "instance/formats.hpp"
#include "visibility/build.hpp"

namespace vp::cli {

namespace fs = std::filesystem;

namespace {
// The reference beside the suite file, when there is one.
std::optional<Reference> suite_reference_file(const SuiteBuildArgs& a) {
  const std::string path =
      !a.reference.empty() ? a.reference : (fs::path(a.suite).parent_path() / "REFERENCE.tsv").string();
  if (a.reference.empty() && !fs::exists(path)) return std::nullopt;
  return read_reference(path);
}
}  // namespace

int suite_build(const SuiteBuildArgs& a) {
  const Campaign suite = read_campaign(a.suite);
  const std::optional<Reference> ref = suite_reference_file(a);
  fs::create_directories(a.output_dir);
  for (const auto& why : suite.skipped) fmt::print(stderr, "suite: skipped {}\n", why);
  std::string listing = "instance\tfile\tfingerprint\tviews\tfaces\tnonzeros\n";
  std::size_t refused = 0, built = 0;
  for (const auto& ci : suite.instances) {
    Instance inst = ci.extract ? build_instance(ci.spec) : read_instance(ci.file, parse_instance_format(ci.format));
    const std::string fp = inst.fingerprint();
    std::string expected;  // a reference fingerprint of this instance that differs, else the one that agrees
    if (ref)
      for (const auto& row : ref->rows)
        if (row.instance == ci.name && (expected.empty() || row.fingerprint != fp)) expected = row.fingerprint;
    if (!expected.empty() && expected != fp) {
      fmt::print(stderr, "suite: {}: fingerprint {} differs from the reference's {}: not written\n", ci.name, fp,
                 expected);
      ++refused;
      continue;
    }
    const std::string file = ci.name + ".vpi";
    write_vpi(inst, (fs::path(a.output_dir) / file).string());
    listing +=
        fmt::format("{}\t{}\t{}\t{}\t{}\t{}\n", ci.name, file, fp, inst.num_views(), inst.num_faces(), inst.nnz());
    ++built;
    fmt::print(stderr, "suite: {} ({} views, {} faces, {} nonzeros, fingerprint {}{})\n", ci.name, inst.num_views(),
               inst.num_faces(), inst.nnz(), fp, expected.empty() ? "" : ", as in the reference");
  }
  write_file_atomic((fs::path(a.output_dir) / "suite.tsv").string(), [&](std::ostream& o) { o << listing; });
  fmt::print(stderr, "suite: {} instances in {}{}\n", built, a.output_dir,
             refused ? fmt::format(", {} refused (fingerprint differs)", refused) : "");
  if (refused) throw InputError(a.suite, "", fmt::format("{} instances differ from the reference", refused));
  return kExitOk;
}

int suite_reference(const SuiteReferenceArgs& a) {
  std::vector<nlohmann::json> records;
  for (const auto& in : a.results) {
    auto part = load_results(in);
    records.insert(records.end(), part.begin(), part.end());
  }
  if (records.empty()) throw InputError(a.results.front(), "", "holds no records");
  Reference ref = reference_from_records(records);
  if (!a.base.empty()) {
    const Reference base = read_reference(a.base);
    try {
      ref = merge_reference(base, ref);
    } catch (const InputError& e) {
      throw InputError(a.base, "", e.reason());
    }
  }
  // Where the values come from: every campaign, build and host among the records.
  std::map<std::string, std::size_t> sources;
  for (const auto& r : records)
    ++sources[fmt::format("{} (commit {}, host {})", r.value("campaign", "?"), r.value("commit", "?"),
                          r.value("host", "?"))];
  ref.comments.push_back(fmt::format(" reference values {} `vpbench suite reference` from {} records:",
                                     a.base.empty() ? "derived by" : "brought up to date by", records.size()));
  for (const auto& [what, n] : sources)
    ref.comments.push_back(fmt::format("   {}: {} record{}", what, n, n == 1 ? "" : "s"));
  write_reference(ref, a.output);
  std::size_t proven = 0;
  for (const auto& r : ref.rows) proven += r.proven;
  fmt::print(stderr, "suite reference: {} rows ({} proven optimal) -> {}\n", ref.rows.size(), proven, a.output);
  return kExitOk;
}

}  // namespace vp::cli
