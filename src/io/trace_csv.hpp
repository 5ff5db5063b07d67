#pragma once
// The CSV trace: a header, then one row per written sample, numbers in the shortest form that
// round-trips exactly (std::to_chars), written through an AtomicFile.
#include <memory>
#include <string>

#include "io/atomic_file.hpp"
#include "sim/closed_loop.hpp"

namespace hexmpc::io {

class CsvTrace final : public sim::TraceSink {
 public:
  /// Writes every `every`-th row; the last row passed before commit() is always written.
  CsvTrace(const std::filesystem::path& file, int every = 1);
  void begin(const std::vector<std::string>& columns) override;
  void row(const double* values, std::size_t count) override;
  /// Writes the held last row if it was skipped, then renames the file into place.
  void commit();
  long rows_written() const { return rows_written_; }

 private:
  void write(const double* values, std::size_t count);
  AtomicFile file_;
  int every_;
  long seen_ = 0, rows_written_ = 0;
  std::vector<double> last_;
  bool last_written_ = true;
  std::string line_;
};

/// Appends the shortest round-trip text of v to out ("nan", "inf" for non-finite values).
void append_number(std::string& out, double v);

}  // namespace hexmpc::io
