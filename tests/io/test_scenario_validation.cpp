// Every validation error: the message names the file, the JSON path and what was expected; the
// exit code is 2; nothing is written.
#include <gtest/gtest.h>

#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

struct BadCase {
  const char* name;
  const char* json;     // the scenario file's text
  const char* path;     // the JSON path the message must name
  const char* expected; // a fragment of what the message says was expected
};

// A valid base to break in one place each.
const char* kBase = R"({"failure": {"case": 1}, "controller": {"type": "open_loop"}, "simulation": {"duration": 0.01}})";

const BadCase kCases[] = {
    {"UnknownTopLevelKey", R"({"simulaton": {}})", "/simulaton", "unknown key"},
    {"UnknownNestedKey", R"({"airframe": {"mas": 1.6}})", "/airframe/mas", "unknown key"},
    {"UnknownIntegratorKey", R"({"simulation": {"integrator": {"rtoll": 1e-8}}})", "/simulation/integrator/rtoll", "unknown key"},
    {"WrongTypeString", R"({"airframe": {"mass": "1.6"}})", "/airframe/mass", "expected a number"},
    {"WrongTypeObject", R"({"initial_state": []})", "/initial_state", "expected an object"},
    {"WrongLength", R"({"failure": {"case": 4}, "cost": {"state_weights": [1,1,1,0.1,0.1,0.1,0.1,0.1,1,0,30,30]}})",
     "/cost/state_weights", "expected 13 numbers, got 12"},
    {"WrongLengthQuaternion", R"({"initial_state": {"quaternion": [1, 0, 0]}})", "/initial_state/quaternion", "expected 4 numbers, got 3"},
    {"NonFiniteNumber", R"({"airframe": {"gravity": 1e999}})", "/airframe/gravity", "expected a finite number"},
    {"NonFiniteInArray", R"({"initial_state": {"velocity": [0, -1e400, 0]}})", "/initial_state/velocity/1", "expected a finite number"},
    {"NonPositiveMass", R"({"airframe": {"mass": 0}})", "/airframe/mass", "expected a mass > 0"},
    {"NegativeMass", R"({"airframe": {"mass": -1.6}})", "/airframe/mass", "expected a mass > 0"},
    {"NonPositiveArmLength", R"({"airframe": {"arm_length": 0}})", "/airframe/arm_length", "expected an arm length > 0"},
    {"AsymmetricInertia", R"({"airframe": {"inertia": [[0.0366, 0.001, 0.0065], [0, 0.0327, 0.0046], [0.0065, 0.0046, 0.0187]]}})",
     "/airframe/inertia", "expected a symmetric matrix"},
    {"IndefiniteInertia", R"({"airframe": {"inertia": {"Ixx": 0.0366, "Iyy": 0.0327, "Izz": 0.0187, "Iyz": 0.05}}})",
     "/airframe/inertia", "expected a positive definite matrix"},
    {"InertiaNotAMatrix", R"({"airframe": {"inertia": [1, 2, 3]}})", "/airframe/inertia/0", "expected 3 numbers"},
    {"UminAboveUmax", R"({"airframe": {"u_min": 6, "u_max": 5}})", "/airframe/u_max", "expected u_max > u_min"},
    {"UminEqualsUmax", R"({"airframe": {"u_min": 6, "u_max": 6}})", "/airframe/u_max", "expected u_max > u_min"},
    {"RotorIndexTooHigh", R"({"failure": {"stopped_rotors": [1, 7]}})", "/failure/stopped_rotors/1", "expected a rotor number 1..6"},
    {"RotorIndexZero", R"({"failure": {"stopped_rotors": [0]}})", "/failure/stopped_rotors/0", "expected a rotor number 1..6"},
    {"RotorListedTwice", R"({"failure": {"stopped_rotors": [2, 2]}})", "/failure/stopped_rotors/1", "listed twice"},
    {"AllRotorsStopped", R"({"failure": {"stopped_rotors": [1, 2, 3, 4, 5, 6]}})", "/failure/stopped_rotors", "at least one rotor"},
    {"FailureCaseTooHigh", R"({"failure": {"case": 8}})", "/failure/case", "expected an integer 1..7"},
    {"FailureCaseZero", R"({"failure": {"case": 0}})", "/failure/case", "expected an integer 1..7"},
    {"FailureCaseNotInteger", R"({"failure": {"case": 1.5}})", "/failure/case", "expected an integer"},
    {"CaseAndRotors", R"({"failure": {"case": 1, "stopped_rotors": [6]}})", "/failure/stopped_rotors", "not both"},
    {"NegativeDuration", R"({"simulation": {"duration": -1}})", "/simulation/duration", "expected a number > 0"},
    {"ZeroTimeStep", R"({"controller": {"dt": 0}})", "/controller/dt", "expected a number > 0"},
    {"UnknownControllerType", R"({"controller": {"type": "pid"}})", "/controller/type", "expected one of \"open_loop\""},
    {"ThrustsWrongLength", R"({"controller": {"thrusts": [1, 2, 3, 4, 5]}})", "/controller/thrusts", "expected 6 numbers, got 5"},
    {"ZeroQuaternion", R"({"initial_state": {"quaternion": [0, 0, 0, 0]}})", "/initial_state/quaternion", "non-zero quaternion"},
    {"NegativeWeight", R"({"cost": {"input_weights": [1, 1, -1, 1, 1, 0]}})", "/cost/input_weights", "expected weights >= 0"},
    {"BadIntegrator", R"({"simulation": {"integrator": {"method": "rk45"}}})", "/simulation/integrator/method", "expected one of"},
    {"DuplicateKey", R"({"airframe": {"mass": 1.6, "mass": 2.0}})", "/airframe/mass", "duplicate key"},
    {"TopLevelNotObject", R"([1, 2])", "/", "expected an object, got an array of 2"},
    {"TruncatedJson", R"({"airframe": {"mass": 1.6)", "", "invalid JSON"},
    {"NaNSpelledAsString", R"({"airframe": {"mass": "NaN"}})", "/airframe/mass", "expected a number"},
};

class ScenarioValidation : public ::testing::TestWithParam<BadCase> {};

TEST_P(ScenarioValidation, NamesPathExitsTwoWritesNothing) {
  const BadCase& c = GetParam();
  const auto dir = scratch_dir();
  const auto file = dir / (std::string(c.name) + ".json");
  write_file(file, c.json);
  const auto out = dir / "out";
  const CliResult r = run_cli({"run", file.string(), "--out", out.string()});
  EXPECT_EQ(r.code, 2) << r.err;
  const std::string expected_prefix = file.string() + ": " + c.path;
  EXPECT_NE(r.err.find(file.string()), std::string::npos) << r.err;
  if (std::string(c.path).size() > 1) {
    EXPECT_NE(r.err.find(expected_prefix + ":"), std::string::npos) << r.err;
  }
  EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << "a bad input must write nothing";
  EXPECT_TRUE(r.out.empty()) << r.out;
  // validate agrees with run.
  const CliResult v = run_cli({"validate", file.string()});
  EXPECT_EQ(v.code, 2);
  EXPECT_EQ(v.err.substr(v.err.find(':') + 2), r.err.substr(r.err.find(':') + 2));
}

INSTANTIATE_TEST_SUITE_P(EveryError, ScenarioValidation, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(ScenarioValidationBase, TheBaseIsValid) {
  const auto dir = scratch_dir();
  write_file(dir / "base.json", kBase);
  const CliResult r = run_cli({"validate", (dir / "base.json").string()});
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(ScenarioValidationBase, MissingFileIsNamed) {
  const auto dir = scratch_dir();
  const CliResult r = run_cli({"run", (dir / "nope.json").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nope.json: no such file"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(ScenarioValidationBase, SetOverrideIsValidatedLikeTheFile) {
  const auto dir = scratch_dir();
  write_file(dir / "base.json", kBase);
  CliResult r = run_cli({"run", (dir / "base.json").string(), "--out", (dir / "out").string(), "--set", "/airframe/mass=-2"});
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
