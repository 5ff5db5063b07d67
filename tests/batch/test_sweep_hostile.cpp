// Hostile sweep files: refused up front with exit 2 and a message naming the sweep file, writing
// nothing.
#include <gtest/gtest.h>

#include "app/signal_guard.hpp"
#include "support/child_process.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

// Found while checking the fuzz target's reach (a base file the fuzzer cannot write): a base file
// holding a JSON array, with "cases", made the expansion's doc["failure"] throw json::type_error
// (exit 1, "internal error").
TEST(SweepHostile, BaseFileThatIsNotAnObjectIsBadInput) {
  const auto dir = scratch_dir();
  write_file(dir / "array.json", "[1, 2]");
  write_file(dir / "spec.json", R"({"base": "array.json", "cases": [1]})");
  for (const auto& args :
       {std::vector<std::string>{"--list"}, std::vector<std::string>{"--out", (dir / "o").string()}}) {
    std::vector<std::string> a{"sweep", (dir / "spec.json").string()};
    a.insert(a.end(), args.begin(), args.end());
    const CliResult r = run_cli(a);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("spec.json: /base: cannot use scenario \"array.json\": "), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("array.json: expected a JSON object, got an array of 2"), std::string::npos)
        << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "o"));
}

TEST(SweepHostile, TooManyRunsAreRefusedBeforeExpanding) {
  const auto dir = scratch_dir();
  std::string values;
  for (int i = 0; i < 1001; ++i) values += (i ? "," : "") + std::to_string(i);
  write_file(
      dir / "spec.json",
      R"({"base": {"failure": {"case": 1}}, "grid": [{"pointer": "/initial_state/position/0", "values": [)" +
          values + R"(]}, {"pointer": "/initial_state/position/1", "values": [)" + values + "]}]}");
  const CliResult r = run_cli({"sweep", (dir / "spec.json").string(), "--out", (dir / "o").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("spec.json: refused: the sweep has 1.002e+06 runs, above the limit of 1000000"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--allow-large"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "o"));
}

TEST(SweepHostile, TracesAboveTheLimitTogetherAreRefused) {
  // Two open-loop runs of 2600 s at 1 ms: each trace about 1.5 GiB (under the 2 GiB limit of a
  // run), both about 3 GiB. With --traces none they would write no traces.
  const auto dir = scratch_dir();
  write_file(dir / "spec.json", R"({"base": {"simulation": {"duration": 2600}},
    "grid": [{"pointer": "/airframe/mass", "values": [1.6, 1.7]}]})");
  const CliResult r =
      run_cli({"sweep", (dir / "spec.json").string(), "--out", (dir / "o").string(), "--traces", "all"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("refused: the sweep's traces would be about 2.9"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(2 runs)"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "o"));
}

TEST(SweepHostile, OneRunAboveTheLimitIsNamed) {
  const auto dir = scratch_dir();
  write_file(
      dir / "spec.json",
      R"({"base": {"failure": {"case": 1}, "controller": {"type": "cgmres", "N": 100000, "kmax": 1000}},
    "set": {"/output/trace": false}, "grid": [{"pointer": "/airframe/mass", "values": [1.6]}]})");
  const CliResult r = run_cli({"sweep", (dir / "spec.json").string(), "--out", (dir / "o").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("refused: run "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(": the controller would need about"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "o"));
}

TEST(SweepHostile, ParallelRunsAboveTheMemoryLimitAreRefused) {
  // One run needs about 3 GiB (dim U = 1.5e6, kmax 250: the GMRES basis); two at once exceed 4 GiB.
  const auto dir = scratch_dir();
  write_file(dir / "spec.json",
             R"({"base": {"failure": {"case": 1}, "controller": {"type": "cgmres", "N": 100000, "kmax": 250},
    "simulation": {"duration": 0.01}}, "set": {"/output/trace": false}, "grid": [{"pointer": "/airframe/mass", "values": [1.6, 1.7]}]})");
  const CliResult r =
      run_cli({"sweep", (dir / "spec.json").string(), "--out", (dir / "o").string(), "-j", "2"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("refused: the sweep's parallel runs would need about 5."), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("lower --jobs"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "o"));
}

// Issue 25: the sweep path of the --set finding. Under a 2 GB `ulimit -v`, `sweep SPEC --list`
// with this "set" padded /cost/dummy_weights with 55 million nulls, and destroying them at the
// InputError allocated as much again inside a destructor: "terminate called after throwing an
// instance of 'std::bad_alloc'" (exit 134). Now exit 2 naming the pointer, in constant memory.
TEST(SweepHostile, SetThroughAMissingElementIsBadInputInConstantMemory) {
  const auto dir = scratch_dir();
  const std::string base = source_path("configs/recommended/case1.json").string();
  write_file(dir / "spec.json", R"({"base": ")" + base + R"(", "set": {"/cost/dummy_weights/55555555/q": 1},
    "grid": [{"pointer": "/airframe/mass", "values": [1.6]}]})");
  const ChildResult r = run_binary({"sweep", (dir / "spec.json").string(), "--list"}, dir, 2000000);
  EXPECT_EQ(r.code, 2) << "signal " << r.signal << ": " << r.err;
  EXPECT_EQ(r.err,
            "hexmpc sweep: " + (dir / "spec.json").string() +
                ": /cost/dummy_weights/55555555/q: --set: index out of range of an array of 6 at "
                "/cost/dummy_weights (a pointer passes only through an existing element, 0..5); in run 0 "
                "(scenario case1)\n");
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_LT(r.max_rss_kb, 256 * 1024);  // the padded array alone took about 0.9 GB
}

// The same through a grid axis's pointers and a random axis's pointer.
TEST(SweepHostile, AxisPointerThroughAMissingElementIsBadInputInConstantMemory) {
  const auto dir = scratch_dir();
  const std::string base =
      R"("base": {"failure": {"case": 1}, "controller": {"type": "cgmres"}, "simulation": {"duration": 0.01}})";
  write_file(dir / "grid.json",
             "{" + base + R"(, "grid": [{"pointer": ["/airframe/mass", "/cost/state_weights/20000000/x"],
    "name": "m", "values": [1.6, 1.7]}]})");
  write_file(dir / "random.json",
             "{" + base + R"(, "random": {"count": 2, "axes": [{"pointer": "/cost/state_weights/777922337",
    "distribution": "uniform", "min": 1, "max": 2}]}})");
  const std::string tail = " (an override replaces an element, 0..12, or appends one at the end, 13 or -)";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"grid.json",
       "/cost/state_weights/20000000/x: --set: index out of range of an array of 13 at /cost/state_weights "
       "(a pointer passes only through an existing element, 0..12); in run 0 (scenario /base)"},
      {"random.json",
       "/cost/state_weights/777922337: --set: index out of range of an array of 13 at /cost/state_weights" +
           tail + "; in run 0 (scenario /base)"},
  };
  for (const auto& [file, message] : cases) {
    for (const auto& extra :
         {std::vector<std::string>{"--list"}, std::vector<std::string>{"--out", (dir / "o").string()}}) {
      std::vector<std::string> args{"sweep", (dir / file).string()};
      args.insert(args.end(), extra.begin(), extra.end());
      const ChildResult r = run_binary(args, dir, 2000000);
      EXPECT_EQ(r.code, 2) << file << ": signal " << r.signal << ": " << r.err;
      EXPECT_EQ(r.err, "hexmpc sweep: " + (dir / file).string() + ": " + message + "\n");
      EXPECT_LT(r.max_rss_kb, 256 * 1024) << file;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "o"));
}

// No exception leaves the sweep path uncaught: one that is not bad input or an output error is
// an internal error (exit 1), as for the other commands. (A signal guard held here makes the
// sweep's own throw std::logic_error.)
TEST(SweepHostile, AnyOtherExceptionIsAnInternalError) {
  const auto dir = scratch_dir();
  write_file(
      dir / "spec.json",
      R"({"base": {"simulation": {"duration": 0.01}}, "grid": [{"pointer": "/airframe/mass", "values": [1.6]}]})");
  const app::SignalGuard held;
  const CliResult r = run_cli({"sweep", (dir / "spec.json").string(), "--out", (dir / "o").string(), "-q"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(r.err, "hexmpc sweep: internal error: SignalGuard: one at a time\n");
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "o"));
}

}  // namespace
}  // namespace hexmpc::test
