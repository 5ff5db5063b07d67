#include "io/trace_rows.hpp"

namespace hexmpc::io {

void DecimatedTrace::row(const double* values, std::size_t count) {
  if (seen_++ % every_ == 0) {
    keep(values, count);
    ++rows_kept_;
    last_kept_ = true;
  } else {
    last_.assign(values, values + count);
    last_kept_ = false;
  }
}

void DecimatedTrace::finish() {
  if (!last_kept_) {
    keep(last_.data(), last_.size());
    ++rows_kept_;
  }
  last_kept_ = true;
}

void TraceBuffer::begin(const sim::TraceSchema& columns) {
  schema_ = columns;
  columns_ = sim::column_names(columns);
  values_.clear();
  values_.reserve(reserve_ * columns.size());
}

}  // namespace hexmpc::io
