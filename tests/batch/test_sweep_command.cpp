// hexmpc sweep and hexmpc merge end to end: jobs, shards, resume, torn lines, merge checks.
#include <gtest/gtest.h>

#include <set>

#include "batch/results_csv.hpp"
#include "batch/sweep_runner.hpp"
#include "sweep_fixtures.hpp"

namespace hexmpc::test {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto nl = text.find('\n', pos);
    v.push_back(text.substr(pos, nl - pos));
    pos = nl == std::string::npos ? text.size() : nl + 1;
  }
  return v;
}

TEST(SweepCommand, JobsOneAndTwoGiveTheSameResultsCgmres) {
  const auto dir = scratch_dir();
  write_file(dir / "spec.json", cgmres_spec());
  const auto r1 = run_cli({"sweep", (dir / "spec.json").string(), "--out", (dir / "j1").string(), "--jobs", "1"});
  ASSERT_EQ(r1.code, 0) << r1.err;
  const auto r2 = run_cli({"sweep", (dir / "spec.json").string(), "--out", (dir / "j2").string(), "--jobs", "2"});
  ASSERT_EQ(r2.code, 0) << r2.err;
  const auto a = comparable_rows(dir / "j1/results.csv"), b = comparable_rows(dir / "j2/results.csv");
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a, b);
  const auto t = batch::read_results(dir / "j1/results.csv");
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(t.header.begin(), t.header.end(), name) - t.header.begin());
  };
  ASSERT_LT(col("max_opt_error"), t.header.size());
  for (const auto& row : t.rows) {
    EXPECT_EQ(row[col("status")], "not_recovered");  // 0.05 s is too short to judge recovery
    EXPECT_FALSE(row[col("max_opt_error")].empty());
    EXPECT_FALSE(row[col("update_us_p99")].empty());
  }
  EXPECT_NE(r1.out.find("ran 4"), std::string::npos) << r1.out;
}

TEST(SweepCommand, ShardsMergedEqualOneSweepAndListMatches) {
  const auto dir = scratch_dir();
  write_file(dir / "spec.json", open_loop_spec());
  const auto spec = (dir / "spec.json").string();
  ASSERT_EQ(run_cli({"sweep", spec, "--out", (dir / "all").string(), "--jobs", "2"}).code, 0);
  std::vector<std::string> shard_dirs, listed;
  for (int k = 1; k <= 4; ++k) {  // 6 runs in 4 shards: sizes 2, 2, 1, 1
    const std::string shard = std::to_string(k) + "/4", out = (dir / ("shard" + std::to_string(k))).string();
    const auto l = run_cli({"sweep", spec, "--list", "--shard", shard});
    ASSERT_EQ(l.code, 0) << l.err;
    for (const auto& id : lines_of(l.out)) listed.push_back(id);
    ASSERT_EQ(run_cli({"sweep", spec, "--out", out, "--shard", shard, "--jobs", "1"}).code, 0);
    shard_dirs.push_back(out);
  }
  EXPECT_EQ(listed.size(), 6u);
  const auto all_ids = lines_of(run_cli({"sweep", spec, "--list"}).out);
  EXPECT_EQ(std::set<std::string>(listed.begin(), listed.end()), std::set<std::string>(all_ids.begin(), all_ids.end()));
  std::vector<std::string> args{"merge"};
  args.insert(args.end(), shard_dirs.begin(), shard_dirs.end());
  args.insert(args.end(), {"--out", (dir / "merged.csv").string(), "--spec", spec, "--require-complete"});
  const auto m = run_cli(args);
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_NE(m.out.find("into 6 runs (0 identical duplicates dropped) of 6 expected"), std::string::npos) << m.out;
  EXPECT_EQ(comparable_rows(dir / "merged.csv"), comparable_rows(dir / "all/results.csv"));
  // The merged rows come in the sweep's order.
  const auto merged = batch::read_results(dir / "merged.csv");
  for (std::size_t i = 0; i < merged.rows.size(); ++i) EXPECT_EQ(merged.rows[i][0], all_ids[i]);
}

TEST(SweepCommand, ResumeSkipsFinishedRunsAndRerunsATornLine) {
  const auto dir = scratch_dir();
  write_file(dir / "spec.json", open_loop_spec());
  const auto spec = (dir / "spec.json").string(), out = (dir / "out").string();
  ASSERT_EQ(run_cli({"sweep", spec, "--out", (dir / "ref").string(), "--jobs", "1"}).code, 0);
  const auto full = lines_of(read_file(dir / "ref/results.csv"));
  ASSERT_EQ(full.size(), 7u);  // header + 6
  // A killed sweep: header, two whole rows, and half of a third.
  std::filesystem::create_directories(out);
  write_file(dir / "out/results.csv", full[0] + "\n" + full[1] + "\n" + full[2] + "\n" + full[3].substr(0, full[3].size() / 2));
  const auto r = run_cli({"sweep", spec, "--out", out, "--jobs", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 already done, ran 4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("torn last line"), std::string::npos) << r.out;
  const auto after = lines_of(read_file(dir / "out/results.csv"));
  ASSERT_EQ(after.size(), 7u);
  EXPECT_EQ(after[1], full[1]);  // kept byte for byte (timing columns included): not re-run
  EXPECT_EQ(after[2], full[2]);
  EXPECT_EQ(comparable_rows(dir / "out/results.csv"), comparable_rows(dir / "ref/results.csv"));
  // Once more: nothing left to do.
  const auto again = run_cli({"sweep", spec, "--out", out});
  EXPECT_NE(again.out.find("6 already done, ran 0"), std::string::npos) << again.out;
  EXPECT_EQ(lines_of(read_file(dir / "out/results.csv")).size(), 7u);
}

TEST(SweepCommand, TracesAllWritesPerRunDirectories) {
  const auto dir = scratch_dir();
  write_file(dir / "spec.json", open_loop_spec());
  const auto spec = (dir / "spec.json").string();
  ASSERT_EQ(run_cli({"sweep", spec, "--out", (dir / "all").string(), "--traces", "all"}).code, 0);
  for (const auto& id : lines_of(run_cli({"sweep", spec, "--list"}).out)) {
    EXPECT_TRUE(std::filesystem::exists(dir / "all/runs" / id / "trace.csv")) << id;
    EXPECT_TRUE(std::filesystem::exists(dir / "all/runs" / id / "summary.json")) << id;
  }
  // Open-loop runs complete: none failed, so --traces failed keeps nothing.
  ASSERT_EQ(run_cli({"sweep", spec, "--out", (dir / "failed").string(), "--traces", "failed"}).code, 0);
  EXPECT_TRUE(std::filesystem::is_empty(dir / "failed/runs"));
}

TEST(SweepCommand, BadArgumentsAreBadInput) {
  const auto dir = scratch_dir();
  write_file(dir / "spec.json", open_loop_spec());
  const auto spec = (dir / "spec.json").string();
  auto r = run_cli({"sweep", spec, "--out", (dir / "o").string(), "--shard", "5/4"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--shard expects K/N"), std::string::npos) << r.err;
  r = run_cli({"sweep", spec});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--out DIR is required"), std::string::npos) << r.err;
  write_file(dir / "bad.json", "{\"base\": \"x.json\", \"grid\": [{\"pointer\": \"/a\", \"values\": 3}]}");
  r = run_cli({"sweep", (dir / "bad.json").string(), "--list"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.json: /base: cannot use scenario"), std::string::npos) << r.err;
  // A results file of another sweep is not appended to.
  std::filesystem::create_directories(dir / "foreign");
  write_file(dir / "foreign/results.csv", "id,other\n");
  r = run_cli({"sweep", spec, "--out", (dir / "foreign").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("columns differ"), std::string::npos) << r.err;
}

TEST(MergeCommand, DetectsDuplicatesConflictsAndMissingRuns) {
  const auto dir = scratch_dir();
  write_file(dir / "spec.json", open_loop_spec());
  const auto spec = (dir / "spec.json").string();
  ASSERT_EQ(run_cli({"sweep", spec, "--out", (dir / "a").string(), "--shard", "1/2"}).code, 0);
  ASSERT_EQ(run_cli({"sweep", spec, "--out", (dir / "b").string(), "--shard", "1/2"}).code, 0);  // the same shard again
  // Identical rows (timing aside) are kept once; without --spec the count comes from sweep.json.
  auto m = run_cli({"merge", (dir / "a").string(), (dir / "b").string(), "--out", (dir / "m.csv").string()});
  EXPECT_EQ(m.code, 0) << m.err;
  EXPECT_NE(m.out.find("merged 6 rows from 2 inputs into 3 runs (3 identical duplicates dropped) of 6 expected"), std::string::npos) << m.out;
  EXPECT_NE(m.err.find("3 runs missing (give --spec to list them)"), std::string::npos) << m.err;
  m = run_cli({"merge", (dir / "a").string(), "--out", (dir / "m2.csv").string(), "--spec", spec, "--require-complete"});
  EXPECT_EQ(m.code, 2);
  EXPECT_NE(m.err.find("3 runs missing:"), std::string::npos) << m.err;
  // A row that differs is a conflict: nothing is written.
  auto lines = lines_of(read_file(dir / "b/results.csv"));
  const auto pos = lines[1].find(",completed,");
  ASSERT_NE(pos, std::string::npos) << lines[1];
  lines[1].replace(pos, 11, ",diverged,");
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  write_file(dir / "b/results.csv", text);
  m = run_cli({"merge", (dir / "a").string(), (dir / "b").string(), "--out", (dir / "m3.csv").string()});
  EXPECT_EQ(m.code, 2);
  EXPECT_NE(m.err.find("1 run ids with conflicting rows"), std::string::npos) << m.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "m3.csv"));
}

}  // namespace
}  // namespace hexmpc::test

namespace hexmpc::test {
namespace {

TEST(BatchRunner, InterruptedSweepWritesNoRowsAndResumes) {
  const auto dir = scratch_dir();
  write_file(dir / "spec.json", open_loop_spec());
  const auto spec = batch::load_sweep_spec(dir / "spec.json");
  const auto e = batch::expand(spec);
  std::atomic<bool> stop{true};
  batch::SweepOptions o;
  o.out_dir = dir / "out";
  o.jobs = 2;
  o.interrupt = &stop;
  const auto rep = batch::run_sweep(spec, e, o);
  EXPECT_TRUE(rep.interrupted);
  EXPECT_EQ(rep.ran, 0u);
  EXPECT_EQ(batch::read_results(dir / "out/results.csv").rows.size(), 0u);
  stop = false;
  const auto again = batch::run_sweep(spec, e, o);
  EXPECT_FALSE(again.interrupted);
  EXPECT_EQ(again.ran, 6u);
  EXPECT_EQ(batch::read_results(dir / "out/results.csv").rows.size(), 6u);
}

}  // namespace
}  // namespace hexmpc::test
