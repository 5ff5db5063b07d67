// The rows a trace keeps (/output/trace_every): the CSV file and the in-memory trace of the Python
// module keep the same ones, and run_scenario fills both from one run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "io/run_scenario.hpp"
#include "io/trace_csv.hpp"
#include "io/trace_rows.hpp"

namespace hexmpc::io {
namespace {

std::vector<double> kept_times(int every, int rows) {
  TraceBuffer b(every);
  b.begin({{"t", "s", "clock"}, {"v", "", "plant"}});
  for (int k = 0; k < rows; ++k) {
    const double row[2] = {static_cast<double>(k), 10.0 * k};
    b.row(row, 2);
  }
  b.finish();
  std::vector<double> t;
  for (std::size_t r = 0; r < b.rows(); ++r) {
    t.push_back(b.values()[2 * r]);
    EXPECT_EQ(b.values()[2 * r + 1], 10.0 * t.back());
  }
  EXPECT_EQ(static_cast<long>(b.rows()), b.rows_kept());
  return t;
}

TEST(TraceRows, EveryKthRowAndAlwaysTheLast) {
  EXPECT_EQ(kept_times(1, 4), (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(kept_times(3, 10), (std::vector<double>{0, 3, 6, 9}));      // the last row is a kept one
  EXPECT_EQ(kept_times(3, 11), (std::vector<double>{0, 3, 6, 9, 10}));  // the held last row added
  EXPECT_EQ(kept_times(5, 1), (std::vector<double>{0}));
}

TEST(TraceRows, MemoryTraceIsTheCsvTrace) {
  Scenario s = load_scenario(std::filesystem::path(HEXMPC_SOURCE_DIR) / "configs/recommended/case1.json",
                             {"/simulation/duration=0.05", "/output/trace_every=4"});
  const auto dir =
      std::filesystem::temp_directory_path() / ("hexmpc_test_trace_rows_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  TraceBuffer memory(s.output.trace_every);
  RunOptions opt;
  opt.out_dir = dir;
  opt.memory_trace = &memory;
  const RunReport rep = run_scenario(s, opt);
  ASSERT_EQ(memory.rows(), 14u);  // samples 0, 4, ..., 48 and the last, 50
  EXPECT_EQ(rep.summary["trace"]["rows"], 14);
  EXPECT_EQ(rep.summary["trace"]["file"], "trace.csv");
  std::ifstream in(dir / "trace.csv");
  std::string line;
  std::getline(in, line);
  std::size_t r = 0;  // the same run wrote both: every cell agrees, update_us included
  const std::size_t cols = memory.columns().size();
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string cell;
    for (std::size_t c = 0; c < cols; ++c) {
      ASSERT_TRUE(std::getline(cells, cell, ','));
      std::string expected;
      append_number(expected, memory.values()[r * cols + c]);
      EXPECT_EQ(cell, expected) << "row " << r << " column " << memory.columns()[c];
    }
    ++r;
  }
  EXPECT_EQ(r, memory.rows());
  std::filesystem::remove_all(dir);

  // Without a file: the summary describes the memory trace.
  TraceBuffer only(s.output.trace_every);
  RunOptions mem;
  mem.memory_trace = &only;
  const RunReport m = run_scenario(s, mem);
  EXPECT_TRUE(m.summary["trace"]["file"].is_null());
  EXPECT_EQ(m.summary["trace"]["rows"], 14);
  EXPECT_EQ(only.rows(), 14u);
}

}  // namespace
}  // namespace hexmpc::io
