#pragma once
// DIR/results.csv: one row per finished run, appended whole. Each row is one write(2) on a file
// opened with O_APPEND, under a mutex, so a kill leaves at most a torn last line; reading ignores
// it (the run is re-run on resume, and the writer cuts it off before appending).
#include <cstddef>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hexmpc::batch {

/// The metric columns after id, seed and the swept parameters.
const std::vector<std::string>& metric_columns();
/// Columns holding measured times: they differ between repeated runs, so merge and the
/// determinism tests compare every column but these.
const std::set<std::string>& timing_columns();

std::vector<std::string> results_header(const std::vector<std::string>& parameter_columns);

/// The metric cells of a run, from its summary (status and message given separately, for runs
/// that threw before producing one).
std::vector<std::string> metric_cells(const std::string& status, const std::string& message, const nlohmann::json& summary);

std::string csv_line(const std::vector<std::string>& cells);  // quoted where needed, ends in '\n'

struct ResultsTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  bool torn_tail = false;        // the file did not end in a newline: its last line was ignored
  std::size_t complete_bytes = 0;  // up to and including the last newline
};

/// Reads a results file. Throws io::InputError on a row whose cell count differs from the header.
ResultsTable read_results(const std::filesystem::path& file);

class ResultsWriter {
 public:
  /// Creates the file with its header, or opens an existing one for appending after checking its
  /// header and cutting off a torn last line. Throws io::OutputError / io::InputError.
  ResultsWriter(const std::filesystem::path& file, const std::vector<std::string>& header);
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  const ResultsTable& existing() const { return existing_; }
  /// Appends one row in a single write. Thread-safe. Throws io::OutputError.
  void append(const std::vector<std::string>& cells);

 private:
  std::filesystem::path file_;
  int fd_ = -1;
  std::mutex mutex_;
  ResultsTable existing_;
};

}  // namespace hexmpc::batch
