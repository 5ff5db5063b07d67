// Every hostile file of tests/data/bad/ keeps its exit code and its whole message, for run and for
// validate: tests/data/bad/messages.json holds them as da9f512 gave them (issue 25: "every file in
// tests/data/bad/ gets the same exit code and message as before"), with the directory of the bad
// files written {bad}, the output directory {out} and a temporary file's process id {pid}. (The
// manifest test, tests/io/test_scenario_validation.cpp, checks the path and a fragment of each.)
// A message changed on purpose is changed in messages.json in the same commit.
#include <gtest/gtest.h>

#include <regex>
#include <set>

#include "io/json_reader.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t i = s.find(from); !from.empty() && i != std::string::npos;
       i = s.find(from, i + to.size())) {
    s.replace(i, from.size(), to);
  }
  return s;
}

TEST(BadInputMessages, EveryHostileFileKeepsItsExitCodeAndMessage) {
  const auto bad = source_path("tests/data/bad");
  const auto manifest = io::parse_json_strict(read_file(bad / "expected.json"), "expected.json");
  const auto golden = io::parse_json_strict(read_file(bad / "messages.json"), "messages.json");
  std::set<std::string> listed, recorded;
  for (const auto& [name, e] : manifest.items()) listed.insert(name);
  for (const auto& [name, g] : golden.items()) recorded.insert(name);
  EXPECT_EQ(listed, recorded) << "tests/data/bad/messages.json records every file of the manifest";
  const auto dir = scratch_dir();
  for (const auto& [name, e] : manifest.items()) {
    if (!golden.contains(name)) continue;
    const std::string out = e.contains("out") ? e["out"].get<std::string>() : (dir / name / "out").string();
    std::vector<std::string> set;
    if (e.contains("set")) set = {"--set", e["set"].get<std::string>()};
    auto normal = [&](std::string text) {
      if (!e.contains("out")) text = replace_all(text, out, "{out}");
      text = replace_all(text, bad.string(), "{bad}");
      return std::regex_replace(text, std::regex(R"(\.trace\.csv\.[0-9]+\.tmp)"), ".trace.csv.{pid}.tmp");
    };
    std::vector<std::string> run{"run", (bad / name).string(), "--out", out},
        validate{"validate", (bad / name).string()};
    run.insert(run.end(), set.begin(), set.end());
    validate.insert(validate.end(), set.begin(), set.end());
    const CliResult r = run_cli(run), v = run_cli(validate);
    const auto& g = golden[name];
    EXPECT_EQ(r.code, g["run_exit"].get<int>()) << name;
    EXPECT_EQ(normal(r.err), g["run"].get<std::string>()) << name;
    EXPECT_TRUE(r.out.empty()) << name << ": " << r.out;
    EXPECT_EQ(v.code, g["validate_exit"].get<int>()) << name;
    EXPECT_EQ(normal(v.err), g["validate"].get<std::string>()) << name;
  }
}

}  // namespace
}  // namespace hexmpc::test
