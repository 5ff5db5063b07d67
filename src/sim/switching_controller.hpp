#pragma once
// A controller switch in flight (Sec. 5, FTO): the first controller flies until the switch time,
// then the second takes over from the state measured at that sample. The second controller has
// not run before, so its first control() call is its own start-up (for C/GMRES, the Newton solve
// of (17) at that state with the horizon (16) growing from zero again). Both controllers must
// log the same trace columns; a column "controller" says which one is flying (0 or 1).
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/types.hpp"
#include "sim/controller.hpp"

namespace hexmpc::sim {

class SwitchingController final : public Controller {
 public:
  SwitchingController(std::unique_ptr<Controller> first, std::unique_ptr<Controller> second,
                      double switch_time)
      : first_(std::move(first)), second_(std::move(second)), switch_time_(switch_time) {
    if (column_names(first_->trace_columns()) != column_names(second_->trace_columns())) {
      throw std::invalid_argument("controllers of a switch must log the same trace columns");
    }
  }

  std::string name() const override { return first_->name() + " -> " + second_->name(); }

  ControlOutput control(double t, const State& measured) override {
    const bool now = !switched_ && t >= switch_time_ - 1e-9;
    if (now) {
      switched_ = true;
      switched_at_ = t;
    }
    ControlOutput out = active().control(t, measured);
    if (now) {
      command_before_switch_ = last_command_;
      command_at_switch_ = out.thrusts;
    }
    last_command_ = out.thrusts;
    return out;
  }

  /// The column a switch adds after the controllers' own: 0 while the first flies, 1 after.
  static TraceColumn switch_column() { return {"controller", "", "controller"}; }
  TraceSchema trace_columns() const override {
    TraceSchema c = first_->trace_columns();
    c.push_back(switch_column());
    return c;
  }
  void trace_values(RowCursor& out) const override {
    active().trace_values(out);
    out.put(switched_ ? 1.0 : 0.0);
  }

  /// The first controller's phases up to the switch, then the second's from it (none when the
  /// run ended before the switch).
  std::vector<ControllerPhase> phases() const override {
    auto out = first_->phases();
    for (auto& p : out) p.to = switched_ ? std::optional<double>(switched_at_) : std::nullopt;
    for (auto p : second_->phases()) {
      p.from = switched_ ? std::optional<double>(switched_at_) : std::nullopt;
      out.push_back(p);
    }
    return out;
  }
  std::optional<SwitchEvent> switch_event() const override {
    return SwitchEvent{switched_, switched_at_, command_before_switch_, command_at_switch_};
  }

  bool switched() const { return switched_; }
  double switched_at() const { return switched_at_; }  // the sample the second took over at
  double switch_time() const { return switch_time_; }
  /// The commands of the last sample before the switch (first controller) and of the first after.
  const Thrusts& command_before_switch() const { return command_before_switch_; }
  const Thrusts& command_at_switch() const { return command_at_switch_; }
  const Controller& first() const { return *first_; }
  const Controller& second() const { return *second_; }

 private:
  Controller& active() { return switched_ ? *second_ : *first_; }
  const Controller& active() const { return switched_ ? *second_ : *first_; }

  std::unique_ptr<Controller> first_, second_;
  double switch_time_;
  bool switched_ = false;
  double switched_at_ = 0.0;
  Thrusts last_command_ = Thrusts::Zero(), command_before_switch_ = Thrusts::Zero(),
          command_at_switch_ = Thrusts::Zero();
};

}  // namespace hexmpc::sim
