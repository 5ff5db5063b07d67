// libFuzzer target: scenario and sweep parsing and validation. The input is JSON text, optionally
// preceded by lines "/json/pointer=VALUE" (each applied as `hexmpc run --set`). Every input goes
// through parse_json_strict, the --set overrides and parse_scenario, and through parse_sweep_spec
// and (for a sweep of at most kMaxExpandedRuns runs) expand(). Only hexmpc::io::InputError may
// escape them: any other exception, crash, hang or sanitizer report is a defect.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>
#include <vector>

#include "batch/expansion.hpp"
#include "batch/sweep_spec.hpp"
#include "io/errors.hpp"
#include "io/json_reader.hpp"
#include "io/scenario.hpp"

namespace {

constexpr double kMaxExpandedRuns = 8;

[[noreturn]] void escaped(const char* stage, const std::exception& e) {
  std::fprintf(stderr, "fuzz_scenario: %s let a %s escape: %s\n", stage, typeid(e).name(), e.what());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hexmpc;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  std::size_t pos = 0;
  while (pos < text.size() && text[pos] == '/') {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;
    overrides.push_back(text.substr(pos, nl - pos));
    pos = nl + 1;
  }
  const std::string body = text.substr(pos);
  // Relative paths (schedules, sweep bases) resolve inside the source tree's configs.
  const std::filesystem::path configs = std::filesystem::path(HEXMPC_SOURCE_DIR) / "configs";

  try {
    nlohmann::json doc = io::parse_json_strict(body, "fuzz.json");
    for (const auto& o : overrides) io::apply_override(doc, o, "fuzz.json");
    const io::Scenario s = io::parse_scenario(doc, "fuzz.json", configs);
    (void)s.resolved.dump();
  } catch (const io::InputError&) {
  } catch (const std::exception& e) {
    escaped("scenario parsing", e);
  }

  try {
    const nlohmann::json doc = io::parse_json_strict(body, "fuzz.json");
    const batch::SweepSpec spec = batch::parse_sweep_spec(doc, "fuzz.json", configs / "sweeps");
    if (batch::count_runs(spec) <= kMaxExpandedRuns) (void)batch::expand(spec);
  } catch (const io::InputError&) {
  } catch (const std::exception& e) {
    escaped("sweep parsing", e);
  }
  return 0;
}
