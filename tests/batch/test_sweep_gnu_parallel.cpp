// The multi-process path for real: shards (and single runs from --list) run by GNU parallel as
// separate hexmpc processes, merged, give the rows of one in-process sweep.
#include <gtest/gtest.h>

#include <cstdlib>

#include "sweep_fixtures.hpp"

namespace hexmpc::test {
namespace {

bool have_parallel() { return std::system("command -v parallel > /dev/null 2>&1") == 0; }

int shell(const std::filesystem::path& dir, const std::string& command) {
  const std::string line = "cd '" + dir.string() + "' && " + command + " > parallel.log 2>&1";
  return std::system(line.c_str());
}

TEST(SweepGnuParallel, ShardsAndListedRunsMergeToTheInProcessSweep) {
  if (!have_parallel()) GTEST_SKIP() << "GNU parallel is not installed (scripts/setup.sh installs it)";
  const auto dir = scratch_dir();
  write_file(dir / "spec.json", open_loop_spec());
  ASSERT_EQ(run_cli({"sweep", (dir / "spec.json").string(), "--out", (dir / "inproc").string(), "--jobs", "2"}).code, 0);
  const std::string hexmpc = HEXMPC_BINARY;

  ASSERT_EQ(shell(dir, "parallel --will-cite --halt now,fail=1 -j2 '" + hexmpc +
                           "' sweep spec.json --shard {}/3 --out shard{} --jobs 1 --quiet ::: 1 2 3"),
            0)
      << read_file(dir / "parallel.log");
  auto m = run_cli({"merge", (dir / "shard1").string(), (dir / "shard2").string(), (dir / "shard3").string(), "--out",
                    (dir / "shards.csv").string(), "--spec", (dir / "spec.json").string(), "--require-complete"});
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(comparable_rows(dir / "shards.csv"), comparable_rows(dir / "inproc/results.csv"));

  ASSERT_EQ(shell(dir, "'" + hexmpc + "' sweep spec.json --list | parallel --will-cite --halt now,fail=1 -j2 '" + hexmpc +
                           "' sweep spec.json --id {} --out one/{} --jobs 1 --quiet"),
            0)
      << read_file(dir / "parallel.log");
  std::vector<std::string> args{"merge"};
  for (const auto& e : std::filesystem::directory_iterator(dir / "one")) args.push_back(e.path().string());
  EXPECT_EQ(args.size(), 7u);
  args.insert(args.end(), {"--out", (dir / "one.csv").string(), "--spec", (dir / "spec.json").string(), "--require-complete"});
  m = run_cli(args);
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(comparable_rows(dir / "one.csv"), comparable_rows(dir / "inproc/results.csv"));
}

}  // namespace
}  // namespace hexmpc::test
