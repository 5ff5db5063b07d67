#include "sim/trace_schema.hpp"

#include <stdexcept>

#include "model/types.hpp"
#include "sim/sensors.hpp"

namespace hexmpc::sim {

namespace {

// The state of Eq. (1) in trace order, with its units.
const TraceSchema& state_columns() {
  static const TraceSchema columns = [] {
    TraceSchema c;
    for (const char* n : {"x", "y", "z"}) c.push_back({n, "m", ""});
    for (const char* n : {"vx", "vy", "vz"}) c.push_back({n, "m/s", ""});
    for (const char* n : {"wx", "wy", "wz"}) c.push_back({n, "rad/s", ""});
    for (const char* n : {"q0", "q1", "q2", "q3"}) c.push_back({n, "", ""});
    return c;
  }();
  return columns;
}

TraceSchema with_source(TraceSchema columns, const std::string& source, const std::string& suffix = "") {
  for (auto& c : columns) {
    c.name += suffix;
    c.source = source;
  }
  return columns;
}

}  // namespace

std::vector<std::string> column_names(const TraceSchema& schema) {
  std::vector<std::string> names;
  names.reserve(schema.size());
  for (const auto& c : schema) names.push_back(c.name);
  return names;
}

void append(TraceSchema& schema, const TraceSchema& columns) {
  schema.insert(schema.end(), columns.begin(), columns.end());
}

TraceSchema clock_columns() { return {{"t", "s", "clock"}}; }

TraceSchema plant_state_columns() {
  TraceSchema c = with_source(state_columns(), "plant");
  for (const char* n : {"roll", "pitch", "yaw"}) c.push_back({n, "rad", "plant"});
  return c;
}

TraceSchema rotor_columns() {
  TraceSchema c;
  for (int i = 1; i <= kRotorCount; ++i) c.push_back({"u" + std::to_string(i), "N", "actuators"});
  for (int i = 1; i <= kRotorCount; ++i) c.push_back({"u" + std::to_string(i) + "_cmd", "N", "controller"});
  return c;
}

TraceSchema sensor_columns(const SensorSettings& sensors) {
  if (sensors.ideal) return {};
  TraceSchema c = with_source(state_columns(), "sensors", "_meas");
  if (sensors.has_accelerometer) {
    for (const char* n : {"acc_x", "acc_y", "acc_z"}) c.push_back({n, "m/s^2", "sensors"});
  }
  if (sensors.has_esc) {
    for (int i = 1; i <= kRotorCount; ++i) c.push_back({"esc_w" + std::to_string(i), "rad/s", "sensors"});
  }
  return c;
}

TraceSchema disturbance_columns(bool active) {
  if (!active) return {};
  TraceSchema c;
  for (const char* n : {"dist_fx", "dist_fy", "dist_fz"}) c.push_back({n, "N", "disturbances"});
  for (const char* n : {"dist_tx", "dist_ty", "dist_tz"}) c.push_back({n, "N m", "disturbances"});
  return c;
}

void RowCursor::overflow() const {
  throw std::logic_error("trace row: a producer wrote more values than the " + std::to_string(size_) +
                         " columns of the schema");
}

void RowCursor::underflow() const {
  throw std::logic_error("trace row: " + std::to_string(at_) + " values written for " +
                         std::to_string(size_) + " columns of the schema");
}

}  // namespace hexmpc::sim
