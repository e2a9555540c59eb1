// libFuzzer targets for every parser vpbench owns. One source, one target per
// VPBENCH_FUZZ_TARGET value (tests/fuzz/CMakeLists.txt). A parser may reject
// its input only with InputError; anything else (a crash, a sanitizer report,
// another exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "campaign/campaign.hpp"
#include "campaign/records.hpp"
#include "core/json.hpp"
#include "explore/pointcloud.hpp"
#include "instance/formats.hpp"
#include "solution/solution.hpp"
#include "solvers/rl/network.hpp"
#include "tours/tour.hpp"
#include "views/views.hpp"

namespace {
// The tour target evaluates what parses against this instance: 3 views over
// 4 unit faces.
const vp::Instance& tiny_instance() {
  static const vp::Instance inst = [] {
    vp::Instance i;
    i.view_cost = {1, 1, 1};
    i.face_weight = {1, 1, 1, 1};
    i.set_offsets = {0, 2, 3, 5};
    i.set_faces = {vp::FaceId(0), vp::FaceId(1), vp::FaceId(2), vp::FaceId(2), vp::FaceId(3)};
    i.finalize("fuzz-tiny");
    return i;
  }();
  return inst;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
#if VPBENCH_FUZZ_TARGET == 1
    vp::Instance inst = vp::parse_vpi(text, "fuzz.vpi");
    (void)vp::vpi_text(inst);
#elif VPBENCH_FUZZ_TARGET == 2
    (void)vp::parse_orlib_scp(text, "fuzz.scp");
#elif VPBENCH_FUZZ_TARGET == 3
    (void)vp::parse_orlib_rail(text, "fuzz.rail");
#elif VPBENCH_FUZZ_TARGET == 4
    (void)vp::solution_from_json(vp::parse_json(text, "fuzz.json"), "fuzz.json");
#elif VPBENCH_FUZZ_TARGET == 5
    (void)vp::parse_views(text, false, "fuzz.csv");
#elif VPBENCH_FUZZ_TARGET == 6
    (void)vp::parse_views(text, true, "fuzz.json");
#elif VPBENCH_FUZZ_TARGET == 7
    nlohmann::json j = vp::parse_json(text, "fuzz-model.json");
    if (j.is_object() && j.contains("network")) (void)vp::rl::ValueNetwork::from_json(j["network"], "fuzz-model.json");
#elif VPBENCH_FUZZ_TARGET == 8
    (void)vp::parse_campaign(text, "fuzz/campaign.json");
#elif VPBENCH_FUZZ_TARGET == 9
    (void)vp::parse_bal(text, "fuzz.bal");
#elif VPBENCH_FUZZ_TARGET == 10
    vp::RecordFile rf = vp::parse_records(text, "fuzz/results.jsonl");
    for (const auto& r : rf.records) (void)vp::outcome_fields(r);
    vp::sort_records(rf.records);
#elif VPBENCH_FUZZ_TARGET == 11
    nlohmann::json t = vp::parse_tour(text, "fuzz-tour.json");
    t["instance_fingerprint"] = tiny_instance().fingerprint();  // reach the evaluation
    vp::EvalOptions opt;
    opt.budget = 2;
    (void)vp::evaluate_tour(tiny_instance(), t, opt);
#elif VPBENCH_FUZZ_TARGET == 12
    vp::Instance inst = vp::parse_vpb(text, "fuzz.vpb");
    (void)vp::vpb_bytes(inst);
#else
#error "unknown VPBENCH_FUZZ_TARGET"
#endif
  } catch (const vp::InputError&) {
  }
  return 0;
}
