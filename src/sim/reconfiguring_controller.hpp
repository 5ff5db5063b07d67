#pragma once
// Reconfiguration on detection (issue 27): the first controller flies until the detector
// isolates a failure; then the controller the builder makes for the isolated set takes over from
// the state measured at that sample (its own start-up, as after the Sec. 5 switch). A second
// isolation that stops more rotors reconfigures again; one that only estimates an efficiency (a
// partial loss, above the detector's stop_below) leaves the flying controller alone, as its model
// has no efficiency to take it. A wrong isolation is flown as isolated. Without a builder the
// detector only watches (its statistics and alarms are reported) and the first controller flies
// throughout. Every controller must log the same trace columns; a column "controller" says
// which one is flying (0, 1, ...), and the detector's columns follow.
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/controller.hpp"
#include "sim/failure_detector.hpp"

namespace hexmpc::sim {

class ReconfiguringController final : public Controller {
 public:
  /// Makes the controller for an isolation (its stopped rotors and efficiencies).
  using Builder = std::function<std::unique_ptr<Controller>(const Isolation&)>;

  ReconfiguringController(std::unique_ptr<Controller> first, std::unique_ptr<FailureDetector> detector,
                          Builder build)
      : detector_(std::move(detector)), build_(std::move(build)) {
    flown_.push_back({std::move(first), 0.0});
  }

  std::string name() const override {
    std::string n = flown_.front().controller->name();
    for (std::size_t i = 1; i < flown_.size(); ++i) n += " -> " + flown_[i].controller->name();
    return n;
  }
  FailureDetector* detector() override { return detector_.get(); }
  const FailureDetector* detector() const override { return detector_.get(); }

  ControlOutput control(double t, const State& measured) override {
    if (build_ && detector_->isolations().size() > reconfigured_) {  // a new isolation (an event)
      reconfigured_ = detector_->isolations().size();
      if (detector_->isolations().back().stopped.stopped_rotors() != flying_set_.stopped_rotors()) {
        flying_set_ = detector_->isolations().back().stopped;
        build_next(t);
      }
    }
    return flown_.back().controller->control(t, measured);
  }

  TraceSchema trace_columns() const override {
    TraceSchema c = flown_.front().controller->trace_columns();
    c.push_back({"controller", "", "controller"});
    for (auto& d : detector_->trace_columns()) c.push_back(d);
    return c;
  }
  void trace_values(RowCursor& out) const override {
    flown_.back().controller->trace_values(out);
    out.put(static_cast<double>(flown_.size() - 1));
    detector_->trace_values(out);
  }

  /// Each controller's phases over the time it flew.
  std::vector<ControllerPhase> phases() const override {
    std::vector<ControllerPhase> out;
    for (std::size_t i = 0; i < flown_.size(); ++i) {
      for (auto p : flown_[i].controller->phases()) {
        p.from = flown_[i].from;
        p.to = i + 1 < flown_.size() ? std::optional<double>(flown_[i + 1].from) : std::nullopt;
        out.push_back(p);
      }
    }
    return out;
  }
  std::size_t reconfigurations() const { return flown_.size() - 1; }

 private:
  // The controller for the latest isolation takes over from t.
  void build_next(double t) {
    std::unique_ptr<Controller> next = build_(detector_->isolations().back());
    if (column_names(next->trace_columns()) != column_names(flown_.front().controller->trace_columns()))
      throw std::logic_error("a reconfigured controller must log the same trace columns as the first");
    flown_.push_back({std::move(next), t});
  }

  struct Flown {
    std::unique_ptr<Controller> controller;
    double from;
  };
  std::unique_ptr<FailureDetector> detector_;
  Builder build_;
  std::vector<Flown> flown_;
  std::size_t reconfigured_ = 0;
  model::RotorFailure flying_set_;  // the stopped set the flying controller is designed for
};

}  // namespace hexmpc::sim
