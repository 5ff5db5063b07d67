// Every validation error: the message names the file, the JSON path and what was expected; the
// exit code is 2 (5 for an output directory that cannot be written); nothing is written.
#include <gtest/gtest.h>

#include <set>

#include "io/json_reader.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

// The hostile scenario files of tests/data/bad/ and what each must give, from its manifest
// tests/data/bad/expected.json: {"FILE.json": {"path", "expected", optional "exit" (default 2),
// "validate_exit" (default: exit), "out" (an output directory to use), "names" (the file the
// message must name, default the scenario), "absent" (the file deliberately does not exist), "set"
// (a --set override given with it)}}.
struct BadCase {
  std::string name;      // the file name
  std::string path;      // the JSON path the message must name ("" or "/": none)
  std::string expected;  // a fragment of what the message says was expected
  int exit = 2;
  int validate_exit = 2;
  std::string out;    // "" : a fresh scratch directory
  std::string names;  // "" : the scenario file
  bool absent = false;
  std::string set;  // "" : no --set
};

std::filesystem::path bad_dir() { return source_path("tests/data/bad"); }

std::vector<BadCase> load_bad_cases() {
  const auto manifest = io::parse_json_strict(read_file(bad_dir() / "expected.json"), "expected.json");
  std::vector<BadCase> cases;
  for (const auto& [name, e] : manifest.items()) {
    BadCase c;
    c.name = name;
    c.path = e.at("path").get<std::string>();
    c.expected = e.at("expected").get<std::string>();
    c.exit = e.value("exit", 2);
    c.validate_exit = e.value("validate_exit", c.exit);
    c.out = e.value("out", std::string());
    c.names = e.value("names", std::string());
    c.absent = e.value("absent", false);
    c.set = e.value("set", std::string());
    cases.push_back(c);
  }
  return cases;
}

// A valid base to break in one place each.
const char* kBase =
    R"({"failure": {"case": 1}, "controller": {"type": "open_loop"}, "simulation": {"duration": 0.01}})";

class ScenarioValidation : public ::testing::TestWithParam<BadCase> {};

TEST_P(ScenarioValidation, NamesPathExitsTwoWritesNothing) {
  const BadCase& c = GetParam();
  const auto dir = scratch_dir();
  const auto file = bad_dir() / c.name;
  ASSERT_EQ(std::filesystem::exists(file), !c.absent) << file;
  const auto out = c.out.empty() ? dir / "out" : std::filesystem::path(c.out);
  const bool out_existed = std::filesystem::exists(out);
  auto with_set = [&c](std::vector<std::string> args) {
    if (!c.set.empty()) args.insert(args.end(), {"--set", c.set});
    return args;
  };
  const CliResult r = run_cli(with_set({"run", file.string(), "--out", out.string()}));
  EXPECT_EQ(r.code, c.exit) << r.err;
  const std::string expected_prefix = file.string() + ": " + c.path;
  EXPECT_NE(r.err.find(c.names.empty() ? file.string() : c.names), std::string::npos) << r.err;
  if (c.path.size() > 1) {
    EXPECT_NE(r.err.find(expected_prefix + ":"), std::string::npos) << r.err;
  }
  EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
  if (!out_existed) {
    EXPECT_FALSE(std::filesystem::exists(out)) << "a bad input must write nothing";
  } else {
    EXPECT_FALSE(std::filesystem::exists(out / "trace.csv"));
    EXPECT_FALSE(std::filesystem::exists(out / "summary.json"));
  }
  EXPECT_TRUE(r.out.empty()) << r.out;
  // validate agrees with run (a bad file), or accepts what only run refuses (limits, outputs).
  const CliResult v = run_cli(with_set({"validate", file.string()}));
  EXPECT_EQ(v.code, c.validate_exit) << v.err;
  if (c.validate_exit == 2) {
    EXPECT_EQ(v.err.substr(v.err.find(':') + 2), r.err.substr(r.err.find(':') + 2));
  }
}

INSTANTIATE_TEST_SUITE_P(EveryError, ScenarioValidation, ::testing::ValuesIn(load_bad_cases()),
                         [](const auto& info) {
                           return info.param.name.substr(0, info.param.name.find('.'));
                         });

TEST(ScenarioValidationBase, EveryHostileFileIsInTheManifest) {
  std::set<std::string> listed, present;
  for (const auto& c : load_bad_cases())
    if (!c.absent) listed.insert(c.name);
  for (const auto& e : std::filesystem::directory_iterator(bad_dir()))
    if (e.path().filename() != "expected.json" && e.path().filename() != "messages.json")
      present.insert(e.path().filename().string());
  EXPECT_EQ(listed, present);
  EXPECT_GE(present.size(), 40u);
}

TEST(ScenarioValidationBase, TheBaseIsValid) {
  const auto dir = scratch_dir();
  write_file(dir / "base.json", kBase);
  const CliResult r = run_cli({"validate", (dir / "base.json").string()});
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(ScenarioValidationBase, SetOverrideIsValidatedLikeTheFile) {
  const auto dir = scratch_dir();
  write_file(dir / "base.json", kBase);
  CliResult r = run_cli(
      {"run", (dir / "base.json").string(), "--out", (dir / "out").string(), "--set", "/airframe/mass=-2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/airframe/mass: expected a mass > 0"), std::string::npos) << r.err;
  r = run_cli({"validate", (dir / "base.json").string(), "--set", "/simulation/durationn=2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/simulation/durationn: unknown key"), std::string::npos) << r.err;
  r = run_cli({"validate", (dir / "base.json").string(), "--set", "simulation/duration=2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--set expects /json/pointer=VALUE"), std::string::npos) << r.err;
  write_file(dir / "with_array.json", R"({"initial_state": {"position": [0, 0, 0]}})");
  r = run_cli({"validate", (dir / "with_array.json").string(), "--set", "/initial_state/position/9=1"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("index out of range"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(ScenarioValidationBase, BadScheduleFileNamesFileAndLine) {
  const auto dir = scratch_dir();
  write_file(dir / "u.csv", "t,u1,u2,u3,u4,u5,u6\n0,1,1,1,1,1,1\n0.5,1,1,x,1,1,1\n");
  write_file(dir / "s.json", R"({"controller": {"schedule": "u.csv"}})");
  const CliResult r = run_cli({"run", (dir / "s.json").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("u.csv: line 3: column u3: expected a finite number"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace
}  // namespace hexmpc::test
