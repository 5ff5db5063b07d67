// configs/README.md's settings table is generated from the field lists (io/scenario_schema.hpp):
// the committed table must be the generated one. HEXMPC_UPDATE_DOCS=1 rewrites it (the prose
// around the markers stays as written).
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

#include "io/json_reader.hpp"
#include "io/scenario.hpp"
#include "io/scenario_schema.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

TEST(ConfigsReadme, SettingsTableIsTheGeneratedOne) {
  const auto file = source_path("configs/README.md");
  const std::string readme = read_file(file);
  const std::string begin = std::string(io::kSettingsTableBegin) + "\n", end = io::kSettingsTableEnd;
  const auto b = readme.find(begin);
  ASSERT_NE(b, std::string::npos) << "no begin marker in " << file;
  const auto e = readme.find(end, b);
  ASSERT_NE(e, std::string::npos) << "no end marker in " << file;
  const std::string committed = readme.substr(b + begin.size(), e - b - begin.size());
  const std::string generated = io::settings_table_markdown();
  if (committed != generated && std::getenv("HEXMPC_UPDATE_DOCS")) {
    write_file(file, readme.substr(0, b + begin.size()) + generated + readme.substr(e));
    GTEST_SKIP() << "rewrote the settings table of " << file;
  }
  EXPECT_EQ(committed, generated) << file << "'s settings table is stale: run HEXMPC_UPDATE_DOCS=1 "
                                  << "./build/hexmpc_tests --gtest_filter='ConfigsReadme.*' and commit it";
}

// Every row has a type, a default and a meaning, and no path is documented twice.
TEST(ConfigsReadme, EveryRowIsComplete) {
  std::set<std::string> paths;
  for (const auto& r : io::scenario_settings()) {
    EXPECT_FALSE(r.path.empty());
    if (r.path.rfind("**", 0) == 0) continue;  // a section's heading
    EXPECT_TRUE(paths.insert(r.path).second) << r.path << " twice";
    EXPECT_FALSE(r.type.empty()) << r.path;
    EXPECT_FALSE(r.value.empty()) << r.path;
    EXPECT_FALSE(r.meaning.empty()) << r.path;
  }
}

// Every value of a resolved scenario (which names every setting) is documented: a key read but
// left out of the table is caught here.
void expect_documented(const nlohmann::json& j, const std::string& path,
                       const std::set<std::string>& documented) {
  for (const auto& [key, value] : j.items()) {
    const std::string p = path + "/" + key;
    if (p.rfind("/plant/", 0) == 0 && documented.count("/airframe" + p.substr(6))) continue;  // as /airframe
    if (path == "/nominal_controller/cost") continue;                                         // as /cost
    // The derived values a resolved scenario adds (ReadForm::resolved).
    static const std::set<std::string> derived{
        "/failure/working_rotors", "/initial_state/given_quaternion_norm",
        "/initial_state/quaternion_normalised", "/controller/schedule_rows"};
    if (value.is_object()) {
      expect_documented(value, p, documented);
    } else if (!derived.count(p) && !value.is_null()) {  // (null: a section left out, e.g. /sensors)
      EXPECT_TRUE(documented.count(p)) << p << " is not in the settings table";
    }
  }
}

TEST(ConfigsReadme, EveryResolvedKeyOfTheShippedScenariosIsDocumented) {
  std::set<std::string> documented;
  for (const auto& r : io::scenario_settings()) documented.insert(r.path);
  for (const auto& f : shipped_scenarios()) {
    SCOPED_TRACE(f.string());
    const io::Scenario s = io::load_scenario(f);
    expect_documented(s.resolved, "", documented);
  }
}

}  // namespace
}  // namespace hexmpc::test
