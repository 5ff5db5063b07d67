// Defects found by the fuzz target (fuzz/fuzz_scenario.cpp) and by hand-written inputs to it,
// each now an InputError (exit 2) instead of an escaped exception (exit 1) or a blow-up.
#include <gtest/gtest.h>

#include <chrono>

#include "io/errors.hpp"
#include "io/json_reader.hpp"
#include "io/scenario.hpp"
#include "support/child_process.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

using nlohmann::json;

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

// Found by a 20-minute fuzz run (issue 25): a --set pointer through an array index beyond the
// array's end made nlohmann pad the array with nulls before anything checked it.
// /cost/state_weights/20000000/x took 1.36 GB and 5.7 s to say "expected 13 numbers, got
// 20000001"; with 777922337 the kernel killed the process, or under ulimit -v it ended "internal
// error: std::bad_alloc" (exit 1). Now exit 2 naming the pointer, in constant memory: checked in a
// child under a 1 GiB address-space limit (ulimit -v) and by its peak resident memory.
TEST(FuzzRegressions, SetThroughAnIndexBeyondAnArrayIsRefusedInConstantMemory) {
  const auto dir = scratch_dir();
  const std::string file = source_path("configs/recommended/case1.json").string();
  const std::string through = " (a pointer passes only through an existing element, 0..12)";
  const std::string at_end = " (an override replaces an element, 0..12, or appends one at the end, 13 or -)";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"/cost/state_weights/20000000/x", "/cost/state_weights" + through},
      {"/cost/state_weights/777922337/x", "/cost/state_weights" + through},
      {"/cost/state_weights/777922337", "/cost/state_weights" + at_end},
      {"/cost/state_weights/14", "/cost/state_weights" + at_end},
      {"/cost/dummy_weights/55555555/q",
       "/cost/dummy_weights (a pointer passes only through an existing element, 0..5)"},
  };
  for (const auto& [pointer, rest] : cases) {
    const ChildResult r = run_binary({"validate", file, "--set", pointer + "=1"}, dir, 1024 * 1024);
    EXPECT_EQ(r.code, 2) << pointer << ": signal " << r.signal << ", " << r.err;
    const std::string array = pointer.rfind("/cost/dummy", 0) == 0 ? "6" : "13";
    EXPECT_EQ(r.err, "hexmpc validate: " + file + ": " + pointer +
                         ": --set: index out of range of an array of " + array + " at " + rest + "\n");
    EXPECT_LT(r.max_rss_kb, 256 * 1024) << pointer;  // the padded array alone took 1.36 GB
  }
}

// What an override may do: replace an element or append one at the end ("-" or the index equal to
// the size), create missing objects, and nothing else; a refusal leaves the document unchanged.
TEST(FuzzRegressions, AnOverrideReplacesOrAppendsAndNothingElse) {
  const json before = json::parse(R"({"a": [1, 2, 3], "o": {"k": 1}, "n": null, "s": 5, "e": []})");
  auto set = [&](json doc, const std::string& pointer) {
    io::apply_override(doc, pointer, json(7), "f.json");
    return doc;
  };
  EXPECT_EQ(set(before, "/a/1")["a"], json::parse("[1, 7, 3]"));
  EXPECT_EQ(set(before, "/a/3")["a"], json::parse("[1, 2, 3, 7]"));
  EXPECT_EQ(set(before, "/a/-")["a"], json::parse("[1, 2, 3, 7]"));
  EXPECT_EQ(set(before, "/e/-")["e"], json::parse("[7]"));
  EXPECT_EQ(set(before, "/o/k")["o"], json::parse(R"({"k": 7})"));
  EXPECT_EQ(set(before, "/o/k~1x")["o"], json::parse(R"({"k": 1, "k/x": 7})"));
  EXPECT_EQ(set(before, "/new/deeper/k")["new"], json::parse(R"({"deeper": {"k": 7}})"));  // missing objects
  EXPECT_EQ(set(before, "/n/x/k")["n"], json::parse(R"({"x": {"k": 7}})"));  // a null on the way
  const std::string a =
      " of an array of 3 at /a (an override replaces an element, 0..2, or appends one at the end, 3 or -)";
  const std::string through_a =
      " of an array of 3 at /a (a pointer passes only through an existing element, 0..2)";
  const std::vector<std::pair<std::string, std::string>> refused{
      {"/a/4", "--set: index out of range" + a},
      {"/a/99999999999999999999", "--set: index out of range" + a},
      {"/a/01", "--set: not an index" + a},
      {"/a/x", "--set: not an index" + a},
      {"/a/3/x", "--set: index out of range" + through_a},
      {"/a/-/x", "--set: index out of range" + through_a},
      {"/a/777922337/x/y", "--set: index out of range" + through_a},
      {"/e/1",
       "--set: index out of range of an array of 0 at /e (an override appends to an empty array: 0 or -)"},
      {"/e/0/x",
       "--set: index out of range of an array of 0 at /e (an empty array has no element to pass through)"},
      {"/n/k", "--set: the parent is null, not an object or array"},
      {"/s/k", "--set: the parent is the number 5, not an object or array"},
      {"/s/k/x", "--set: /s is the number 5, not an object or array"},
      {"/a/0/x", "--set: the parent is the number 1, not an object or array"},
      {"/a~2",
       "--set: invalid JSON pointer ([json.exception.parse_error.108] parse error: escape character '~' must "
       "be "
       "followed with '0' or '1')"},
  };
  for (const auto& [pointer, message] : refused) {
    json doc = before;
    try {
      io::apply_override(doc, pointer, json(7), "f.json");
      ADD_FAILURE() << pointer << ": no error";
    } catch (const io::InputError& e) {
      EXPECT_EQ(e.file(), "f.json");
      EXPECT_EQ(e.path(), pointer);
      EXPECT_EQ(e.message(), message) << pointer;
    }
    EXPECT_EQ(doc, before) << pointer;
  }
  json top = json::array({1});  // an array at the top
  try {
    io::apply_override(top, "/5", json(7), "f.json");
    ADD_FAILURE() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.message(),
              "--set: index out of range of an array of 1 at the document (an override replaces an "
              "element, 0..0, or appends one at the end, 1 or -)");
  }
}

}  // namespace
}  // namespace hexmpc::test
