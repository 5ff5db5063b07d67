// The Slurm path for real when a Slurm controller answers (skipped otherwise): a job array of
// scripts/sweep-slurm.sh, each task one shard, merged, gives the rows of one in-process sweep.
#include <gtest/gtest.h>

#include <cstdlib>

#include "sweep_fixtures.hpp"

namespace hexmpc::test {
namespace {

bool slurm_answers() { return std::system("timeout 3 sinfo -h -t idle,mix -o %n 2>/dev/null | grep -q .") == 0; }

TEST(SweepSlurm, JobArrayShardsMergeToTheInProcessSweep) {
  if (!slurm_answers()) GTEST_SKIP() << "no Slurm controller with an idle node answers (see docs/sweeps.md)";
  const auto dir = scratch_dir();
  write_file(dir / "spec.json", open_loop_spec());
  ASSERT_EQ(run_cli({"sweep", (dir / "spec.json").string(), "--out", (dir / "inproc").string()}).code, 0);
  const std::string cmd = "cd '" + dir.string() + "' && HEXMPC='" + HEXMPC_BINARY +
                          "' timeout 120 sbatch --wait --array=0-2 --cpus-per-task=1 --time=5 '" +
                          source_path("scripts/sweep-slurm.sh").string() + "' spec.json out > sbatch.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir / "sbatch.log");
  const auto m = run_cli({"merge", (dir / "out/shard-0").string(), (dir / "out/shard-1").string(),
                          (dir / "out/shard-2").string(), "--out", (dir / "merged.csv").string(), "--spec",
                          (dir / "spec.json").string(), "--require-complete"});
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(comparable_rows(dir / "merged.csv"), comparable_rows(dir / "inproc/results.csv"));
}

}  // namespace
}  // namespace hexmpc::test
