#pragma once
// The CSV trace: a header, then one row per written sample, numbers in the shortest form that
// round-trips exactly (std::to_chars), written through an AtomicFile.
#include <memory>
#include <string>

#include "io/atomic_file.hpp"
#include "io/trace_rows.hpp"

namespace hexmpc::io {

class CsvTrace final : public DecimatedTrace {
 public:
  /// Writes every `every`-th row; the last row passed before commit() is always written.
  CsvTrace(const std::filesystem::path& file, int every = 1);
  void begin(const sim::TraceSchema& columns) override;
  /// Writes the held last row if it was skipped, then renames the file into place.
  void commit();
  long rows_written() const { return rows_kept(); }

 private:
  void keep(const double* values, std::size_t count) override;
  AtomicFile file_;
  std::string line_;
};

/// Appends the shortest round-trip text of v to out ("nan", "inf" for non-finite values).
void append_number(std::string& out, double v);

}  // namespace hexmpc::io
