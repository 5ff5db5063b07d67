#pragma once
// The failure known at once (issue 27's reference): a "detector" told the failure events, which
// isolates each at the first sample at or after its time, with the true stopped set and
// efficiencies. It is not a detector a vehicle could have; it is the control of the experiments,
// so that "recovered with the detector" and "with the failure known at once" fly the same
// reconfiguration and differ only in the detection.
#include <vector>

#include "sim/actuators.hpp"
#include "sim/failure_detector.hpp"

namespace hexmpc::sim {

class OracleDetector final : public FailureDetector {
 public:
  explicit OracleDetector(std::vector<FailureEvent> events) : events_(std::move(events)) {
    isolations_.reserve(events_.size());
  }

  std::string name() const override { return "oracle"; }
  bool observe(const DetectorInput& in) override {
    const std::size_t before = conditions_.events_reached;
    conditions_.advance(events_, in.t);
    if (conditions_.events_reached == before) return false;
    Isolation iso;
    iso.t = in.t;
    iso.stopped = conditions_.stopped();
    iso.efficiency = conditions_.efficiency;
    isolations_.push_back(iso);
    return true;
  }
  const std::vector<Isolation>& isolations() const override { return isolations_; }
  const std::vector<Alarm>& alarms() const override { return alarms_; }
  TraceSchema trace_columns() const override { return {}; }
  void trace_values(RowCursor&) const override {}
  Report figures() const override { return {}; }

 private:
  std::vector<FailureEvent> events_;
  RotorConditions conditions_;
  std::vector<Isolation> isolations_;
  std::vector<Alarm> alarms_;
};

}  // namespace hexmpc::sim
