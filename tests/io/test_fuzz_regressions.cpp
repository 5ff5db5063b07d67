// Defects found by the fuzz target (fuzz/fuzz_scenario.cpp) and by hand-written inputs to it,
// each now an InputError (exit 2) instead of an escaped exception (exit 1) or a blow-up.
#include <gtest/gtest.h>

#include <chrono>

#include "io/errors.hpp"
#include "io/json_reader.hpp"
#include "io/scenario.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

const char* kBase = R"({"failure": {"case": 1}, "simulation": {"duration": 0.01}})";

// Found by libFuzzer (crash-b83c1451...): a --set VALUE that is not JSON becomes a string as
// given; with invalid UTF-8 its message (describe() -> dump()) threw json::type_error 316.
TEST(FuzzRegressions, SetValueWithInvalidUtf8IsBadInput) {
  const auto dir = scratch_dir();
  write_file(dir / "s.json", kBase);
  CliResult r = run_cli({"validate", (dir / "s.json").string(), "--set", "/controller/type=\"cgmres\"",
                         "--set", "/controller/kmax=3\xa0"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("/controller/kmax: expected an integer, got the string \"3\xef\xbf\xbd\""),
            std::string::npos)
      << r.err;  // the invalid byte shown as U+FFFD
  r = run_cli({"validate", (dir / "s.json").string(), "--set", "/simulation/duration=1\xa0"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("/simulation/duration: expected a number, got the string"), std::string::npos)
      << r.err;
  // A string field would have carried it into summary.json, whose dump() threw after the run.
  r = run_cli({"run", (dir / "s.json").string(), "--out", (dir / "out").string(), "--set", "/name=bad\xff"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("/name: expected a string of valid UTF-8"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

// Found by a hand-written input to the fuzz target: an array index of 20 digits made std::stoul
// throw std::out_of_range out of apply_override.
TEST(FuzzRegressions, SetIndexBeyondUnsignedLongIsBadInput) {
  const auto dir = scratch_dir();
  write_file(dir / "s.json", R"({"initial_state": {"position": [0, 0, 0]}})");
  const CliResult r = run_cli(
      {"validate", (dir / "s.json").string(), "--set", "/initial_state/position/99999999999999999999=1"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(
      r.err.find("/initial_state/position/99999999999999999999: --set: index out of range of an array of 3"),
      std::string::npos)
      << r.err;
}

// Found by a hand-written input to the fuzz target: every parser frame kept its path, so depth d
// cost O(d^2) bytes; 200 000 nested '[' (400 kB) took more than 2 GB. Now the depth is limited.
TEST(FuzzRegressions, DeepNestingIsRefusedAtTheLimit) {
  auto nested = [](std::size_t depth) {  // depth containers in all: the top object and arrays
    return "{\"description\": " + std::string(depth - 1, '[') + std::string(depth - 1, ']') + "}";
  };
  EXPECT_NO_THROW(io::parse_json_strict(nested(io::kMaxJsonDepth), "f.json"));
  try {
    io::parse_json_strict(nested(io::kMaxJsonDepth + 1), "f.json");
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    std::string path = "/description";
    for (std::size_t i = 0; i + 1 < io::kMaxJsonDepth; ++i) path += "/0";  // the 65th container
    EXPECT_EQ(e.file(), "f.json");
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(e.message().find("nested deeper than 64 levels"), std::string::npos) << e.what();
  }
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(io::parse_json_strict(nested(200000), "f.json"), io::InputError);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
}

}  // namespace
}  // namespace hexmpc::test
