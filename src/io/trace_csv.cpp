#include "io/trace_csv.hpp"

#include <charconv>

namespace hexmpc::io {

void append_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

CsvTrace::CsvTrace(const std::filesystem::path& file, int every) : DecimatedTrace(every), file_(file) {}

void CsvTrace::begin(const sim::TraceSchema& columns) {
  std::string h;
  for (std::size_t i = 0; i < columns.size(); ++i) h += (i ? "," : "") + columns[i].name;
  file_.stream() << h << '\n';
}

void CsvTrace::keep(const double* values, std::size_t count) {
  line_.clear();
  for (std::size_t i = 0; i < count; ++i) {
    if (i) line_.push_back(',');
    append_number(line_, values[i]);
  }
  line_.push_back('\n');
  file_.stream() << line_;
}

void CsvTrace::commit() {
  finish();
  file_.commit();
}

}  // namespace hexmpc::io
