#include "batch/results_csv.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "batch/expansion.hpp"
#include "io/errors.hpp"

namespace hexmpc::batch {

using nlohmann::json;

namespace {

// A summary value as a cell: numbers shortest-exact, booleans true/false, absent empty.
std::string pick(const json& j, const char* pointer) {
  const json::json_pointer p(pointer);
  if (!j.is_object() || !j.contains(p)) return "";
  const json& v = j.at(p);
  if (v.is_number_float()) return format_number(v.get<double>());
  if (v.is_number()) return v.dump();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {  // a list of integers (rotor numbers) as "2 6"
    std::string out;
    for (const auto& e : v) {
      if (!e.is_number_integer()) return "";
      out += (out.empty() ? "" : " ") + e.dump();
    }
    return out;
  }
  return "";
}

struct Metric {
  const char* column;
  const char* pointer;
};

const std::vector<Metric>& metrics() {
  static const std::vector<Metric> m = {
      {"t_end", "/ended_at/t"},
      {"final_position_error", "/final/position_error"},
      {"final_tilt_deg", "/final/tilt_deg"},
      {"min_altitude", "/metrics/min_altitude"},
      {"max_tilt_deg", "/metrics/max_tilt_deg"},
      {"recovered", "/recovery/recovered"},
      {"window_horizontal_error", "/recovery/checks/horizontal_error/value"},
      {"window_vertical_error", "/recovery/checks/vertical_error/value"},
      {"window_tilt_deg", "/recovery/checks/tilt_deg/value"},
      {"window_mean_drift", "/recovery/checks/mean_drift/value"},
      {"thrust_bound_violation_after_settle", "/recovery/checks/thrust_bound_violation_after_settle/value"},
      {"saturated_samples", "/saturation/saturated_samples"},
      {"initial_opt_error", "/controller/initial_solve/optimality_error"},
      {"max_opt_error", "/controller/max_opt_error"},
      {"max_opt_error_t", "/controller/max_opt_error_t"},
      {"gmres_iterations_mean", "/controller/gmres/iterations_mean"},
      {"gmres_not_reached", "/controller/gmres/not_reached"},  // empty without gmres_tolerance
      {"plant_steps", "/integrator/steps"},
      // The residual safeguard, or the converged reference's solves: empty when neither ran.
      {"safeguard_samples", "/controller/safeguard/samples"},
      {"safeguard_steps", "/controller/safeguard/steps"},
      {"safeguard_max_final_opt_error", "/controller/safeguard/max_final_opt_error"},
      {"step_limited_updates", "/controller/step_limit/limited_updates"},
      {"restarts", "/controller/restart/restarts"},
      {"solve_not_converged", "/controller/solve/not_converged"},
      {"solve_max_steps", "/controller/solve/max_steps"},
      {"solve_max_final_opt_error", "/controller/solve/max_final_opt_error"},
      // In-flight failures (Sec. 5): empty for failures from t = 0.
      {"lost_control", "/events/after_failure/lost_control"},
      {"lost_control_by", "/events/after_failure/lost_control_by"},
      {"after_failure_max_altitude_drop", "/events/after_failure/max_altitude_drop"},
      {"after_failure_max_tilt_deg", "/events/after_failure/max_tilt_deg"},
      {"switch_max_rotor_jump", "/events/controller_switch/max_working_rotor_jump"},
      {"hold_max_vertical_error", "/events/hold/max_vertical_error"},
      {"hold_max_horizontal_error", "/events/hold/max_horizontal_error"},
      {"held", "/events/hold/held"},
      // A failure detector (issue 27): empty without one.
      {"detected", "/detection/detected"},
      {"detection_t", "/detection/first_isolation_t"},
      {"detection_delay", "/detection/first_delay"},
      {"detected_stopped_rotors", "/detection/stopped_rotors"},
      {"detection_correct", "/detection/all_correct"},
      {"detection_last_correct", "/detection/last_correct"},
      {"detection_isolations", "/detection/isolation_count"},
      {"detection_false_alarms", "/detection/false_alarms"},
      {"detection_alarms", "/detection/alarm_count"},
      {"detection_max_statistic", "/detection/max_statistic"},
      {"detection_min_runner_up_gap", "/detection/min_runner_up_gap"},
      {"detection_max_ambiguous_for", "/detection/max_ambiguous_for"},
      {"wall_s", "/timing/wall_s"},
      {"update_us_median", "/timing/update_us/median"},
      {"update_us_p99", "/timing/update_us/p99"},
      {"update_us_max", "/timing/update_us/max"},
      {"update_us_p999", "/timing/update_us/p999"},
      {"largest_update_path", "/timing/controller/largest_update/path"},  // the slowest update's path
  };
  return m;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        cells.back() += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        cells.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

}  // namespace

const std::vector<std::string>& metric_columns() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> v{"status", "message"};
    for (const auto& m : metrics()) v.push_back(m.column);
    return v;
  }();
  return c;
}

const std::set<std::string>& timing_columns() {
  static const std::set<std::string> c{"wall_s",        "update_us_median", "update_us_p99",
                                       "update_us_max", "update_us_p999",   "largest_update_path"};
  return c;
}

std::vector<std::string> results_header(const std::vector<std::string>& parameter_columns) {
  std::vector<std::string> h{"id", "seed"};
  h.insert(h.end(), parameter_columns.begin(), parameter_columns.end());
  h.insert(h.end(), metric_columns().begin(), metric_columns().end());
  return h;
}

std::vector<std::string> metric_cells(const std::string& status, const std::string& message,
                                      const json& summary) {
  std::vector<std::string> v{status, message};
  for (const auto& m : metrics()) v.push_back(pick(summary, m.pointer));
  return v;
}

std::string csv_line(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) line += ',';
    const std::string& c = cells[i];
    if (c.find_first_of(",\"\n\r") == std::string::npos) {
      line += c;
      continue;
    }
    line += '"';
    for (char ch : c) {
      if (ch == '\n' || ch == '\r')
        line += ' ';  // one row, one line
      else if (ch == '"')
        line += "\"\"";
      else
        line += ch;
    }
    line += '"';
  }
  return line + '\n';
}

ResultsTable read_results(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw io::InputError(file.string(), "", "cannot read the results file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  ResultsTable t;
  const auto last_nl = text.rfind('\n');
  t.complete_bytes = last_nl == std::string::npos ? 0 : last_nl + 1;
  t.torn_tail = t.complete_bytes != text.size();
  std::size_t pos = 0, line_no = 0;
  while (pos < t.complete_bytes) {
    const auto nl = text.find('\n', pos);
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (line.empty()) continue;
    auto cells = split_csv_line(line);
    if (t.header.empty()) {
      t.header = std::move(cells);
    } else if (cells.size() != t.header.size()) {
      throw io::InputError(
          file.string(), "line " + std::to_string(line_no),
          "expected " + std::to_string(t.header.size()) + " cells, got " + std::to_string(cells.size()));
    } else {
      t.rows.push_back(std::move(cells));
    }
  }
  return t;
}

ResultsWriter::ResultsWriter(const std::filesystem::path& file, const std::vector<std::string>& header)
    : file_(file) {
  std::error_code ec;
  const bool exists = std::filesystem::exists(file, ec);
  if (exists) {
    existing_ = read_results(file);
    if (!existing_.header.empty() && existing_.header != header) {
      throw io::InputError(
          file.string(), "line 1",
          "the columns differ from this sweep's (a different sweep file wrote here? use another --out)");
    }
    if (existing_.torn_tail) std::filesystem::resize_file(file, existing_.complete_bytes, ec);
    if (ec) throw io::OutputError("cannot cut the torn last line of " + file.string() + ": " + ec.message());
  }
  fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw io::OutputError("cannot open " + file.string() + ": " + std::strerror(errno));
  if (!exists || existing_.header.empty()) {
    existing_.header = header;
    append(header);
  }
}

ResultsWriter::~ResultsWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void ResultsWriter::append(const std::vector<std::string>& cells) {
  const std::string line = csv_line(cells);
  std::lock_guard<std::mutex> lock(mutex_);
  const ssize_t n = ::write(fd_, line.data(), line.size());
  if (n != static_cast<ssize_t>(line.size())) {
    throw io::OutputError("cannot append to " + file_.string() + ": " +
                          (n < 0 ? std::strerror(errno) : "short write"));
  }
}

}  // namespace hexmpc::batch
