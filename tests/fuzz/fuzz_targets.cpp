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
#include "core/json.hpp"
#include "explore/pointcloud.hpp"
#include "instance/formats.hpp"
#include "solution/solution.hpp"
#include "solvers/rl/network.hpp"
#include "views/views.hpp"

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
#else
#error "unknown VPBENCH_FUZZ_TARGET"
#endif
  } catch (const vp::InputError&) {
  }
  return 0;
}
