#pragma once
// One schema for trace.csv: every column is {name, unit, source}, declared once by the producer
// that writes it (the clock, the plant, the actuators, the sensors, the disturbances, the
// controller). The closed loop, the memory estimate (io/resource_limits), the summary's list of
// columns, the Python trace and docs/trace_columns.md all read these tables; the values go
// through a RowCursor, which refuses a row that its producers filled with more or fewer values
// than their columns, so a column cannot be counted wrong.
#include <cstddef>
#include <string>
#include <vector>

namespace hexmpc::sim {

struct SensorSettings;

struct TraceColumn {
  std::string name;
  std::string unit;    // SI, "" for a pure number
  std::string source;  // the producer: clock, plant, actuators, controller, sensors, disturbances
};
using TraceSchema = std::vector<TraceColumn>;

/// The column names of a schema, in order (the CSV header).
std::vector<std::string> column_names(const TraceSchema& schema);

/// Appends `columns` to `schema`.
void append(TraceSchema& schema, const TraceSchema& columns);

/// The producers' tables. Row k's values, in this order: t; the true state at t_k (Eq. 1) and its
/// ZYX Euler angles (A.8)-(A.10); the rotors' thrusts over [t_k, t_k+1) (u1..u6); the command
/// (u1_cmd..u6_cmd); with non-ideal sensors, the reading the controller got; with a disturbance,
/// its force (world frame) and torque (body frame) over the sample; then the controller's own.
TraceSchema clock_columns();                                // t
TraceSchema plant_state_columns();                          // x .. q3, roll, pitch, yaw
TraceSchema rotor_columns();                                // u1..u6 (actuators), u1_cmd..u6_cmd (controller)
TraceSchema sensor_columns(const SensorSettings& sensors);  // x_meas .. q3_meas, or none
TraceSchema disturbance_columns(bool active);               // dist_fx .. dist_tz, or none

/// A row's values, written in schema order. put() past the row's end throws std::logic_error, and
/// so does finish() when a value is missing: a producer that writes a column it did not declare
/// (or declares one it does not write) fails the first row it logs.
class RowCursor {
 public:
  RowCursor(double* row, std::size_t size) : row_(row), size_(size) {}
  void put(double value) {
    if (at_ == size_) overflow();
    row_[at_++] = value;
  }
  std::size_t written() const { return at_; }
  void finish() const {
    if (at_ != size_) underflow();
  }

 private:
  [[noreturn]] void overflow() const;
  [[noreturn]] void underflow() const;
  double* row_;
  std::size_t size_, at_ = 0;
};

}  // namespace hexmpc::sim
