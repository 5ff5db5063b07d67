#pragma once
// A trace sink that keeps the columns and rows in memory, for closed-loop tests.
#include <string>
#include <vector>

#include "sim/closed_loop.hpp"

namespace hexmpc::test {

struct MemoryTrace final : sim::TraceSink {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  void begin(const sim::TraceSchema& c) override { columns = sim::column_names(c); }
  void row(const double* v, std::size_t n) override { rows.emplace_back(v, v + n); }
};

}  // namespace hexmpc::test
