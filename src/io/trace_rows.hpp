#pragma once
// Which trace rows are kept: every `every`-th sample (/output/trace_every) and always the last one.
// The CSV trace (trace_csv.hpp) and the in-memory trace (TraceBuffer, for the Python module) keep
// the same rows.
#include <cstddef>
#include <string>
#include <vector>

#include "sim/closed_loop.hpp"

namespace hexmpc::io {

class DecimatedTrace : public sim::TraceSink {
 public:
  explicit DecimatedTrace(int every) : every_(every < 1 ? 1 : every) {}
  void row(const double* values, std::size_t count) final;
  /// Keeps the held last row if it was skipped. Call once, after the run.
  void finish();
  long rows_kept() const { return rows_kept_; }
  int every() const { return every_; }

 protected:
  virtual void keep(const double* values, std::size_t count) = 0;

 private:
  int every_;
  long seen_ = 0, rows_kept_ = 0;
  std::vector<double> last_;
  bool last_kept_ = true;
};

/// The kept rows in memory, row-major: value(r, c) = values()[r * columns().size() + c].
class TraceBuffer final : public DecimatedTrace {
 public:
  /// `expected_rows`: reserved up front (0: none).
  explicit TraceBuffer(int every = 1, std::size_t expected_rows = 0)
      : DecimatedTrace(every), reserve_(expected_rows) {}
  void begin(const sim::TraceSchema& columns) override;
  const std::vector<std::string>& columns() const { return columns_; }
  const sim::TraceSchema& schema() const { return schema_; }  // with each column's unit and source
  const std::vector<double>& values() const { return values_; }
  std::size_t rows() const { return columns_.empty() ? 0 : values_.size() / columns_.size(); }

 private:
  void keep(const double* values, std::size_t count) override {
    values_.insert(values_.end(), values, values + count);
  }
  std::size_t reserve_;
  sim::TraceSchema schema_;
  std::vector<std::string> columns_;
  std::vector<double> values_;
};

}  // namespace hexmpc::io
