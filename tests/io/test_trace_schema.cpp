// One schema for trace.csv (src/sim/trace_schema.hpp): the memory estimate counts the columns a
// run writes, the estimate bounds the bytes, every column has a unit and a producer, a producer
// that miscounts fails its first row, and docs/trace_columns.md is the schema's own rendering.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <sstream>

#include "io/controller_factory.hpp"
#include "io/resource_limits.hpp"
#include "io/scenario.hpp"
#include "sim/cgmres_report.hpp"
#include "sim/closed_loop.hpp"
#include "sim/esc_detector.hpp"
#include "sim/sensors.hpp"
#include "sim/switching_controller.hpp"
#include "sim/wrench_detector.hpp"
#include "solver/solver_settings.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string c; std::getline(in, c, ',');) out.push_back(c);
  return out;
}

// Every optional column at once: the sensors' reading, a disturbance, multiple shooting, the
// residual safeguard's two, GMRES's iterations, the prediction diagnostics and the switch's
// (Sec. 5 FTO).
const std::vector<std::string> kEveryColumn = {
    "/simulation/duration=0.3",
    "/simulation/recovery/window=0.1",
    "/failure/time=0.1",
    "/controller_switch/delay=0.05",
    "/plant/disturbance={\"force\": [0.1, 0, 0], \"torque_noise_std\": 0.001}",
    "/controller/shooting=multiple",
    "/controller/safeguard_corrections=2",
    "/controller/gmres_tolerance=0.1",
    "/controller/prediction_diagnostics=true"};

TEST(TraceSchema, TheEstimateCountsEveryColumnTheRunWritesAndBoundsItsBytes) {
  const auto dir = scratch_dir();
  const std::string file = source_path("configs/experiment/fto.json").string();
  std::vector<std::string> args{"run", file, "--out", (dir / "run").string(), "-q"};
  for (const auto& s : kEveryColumn) args.insert(args.end(), {"--set", s});
  const CliResult r = run_cli(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string trace = read_file(dir / "run" / "trace.csv");
  const std::vector<std::string> header = split(trace.substr(0, trace.find('\n')));

  const io::Scenario s = io::load_scenario(file, kEveryColumn);
  const io::ResourceEstimate e = io::estimate_run(s, true);
  EXPECT_EQ(e.trace_columns, static_cast<double>(header.size()));
  // The names too, in order, from the specification alone (nothing built).
  const auto planned =
      sim::column_names(io::trace_schema(io::plan_controllers(s, {}), s.simulation, s.plant));
  EXPECT_EQ(planned, header);
  for (const char* c : {"x_meas", "dist_tz", "newton_steps", "corrected_opt_error", "gmres_iterations",
                        "shooting_defect", "horizon_T", "pred_q_norm_min", "controller"}) {
    EXPECT_NE(std::find(header.begin(), header.end(), c), header.end()) << c;
  }
  // The size: 21 bytes per value errs high (kTraceBytesPerValue); within 1.5x of the real trace.
  const double actual = static_cast<double>(std::filesystem::file_size(dir / "run" / "trace.csv"));
  EXPECT_GE(e.trace_bytes, actual);
  EXPECT_LE(e.trace_bytes, 1.5 * actual);
}

TEST(TraceSchema, TheEscTelemetryAndDetectorColumnsArePlannedAsWritten) {
  const auto dir = scratch_dir();
  const std::string file = source_path("configs/detection/hover.json").string();
  const std::vector<std::string> sets{"/simulation/duration=2.05", "/simulation/recovery/window=0.01",
                                      "/sensors/esc={\"rate\": 1000}", "/detector/type=esc"};
  std::vector<std::string> args{"run", file, "--out", (dir / "run").string(), "-q"};
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  const CliResult r = run_cli(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string trace = read_file(dir / "run" / "trace.csv");
  const std::vector<std::string> header = split(trace.substr(0, trace.find('\n')));
  const io::Scenario s = io::load_scenario(file, sets);
  EXPECT_EQ(sim::column_names(io::trace_schema(io::plan_controllers(s, {}), s.simulation, s.plant)), header);
  EXPECT_EQ(io::estimate_run(s, true).trace_columns, static_cast<double>(header.size()));
  const auto at = [&](const std::string& c) {
    return std::find(header.begin(), header.end(), c) - header.begin();
  };
  EXPECT_EQ(at("esc_w1"), at("acc_z") + 1);
  EXPECT_EQ(at("det_r_w6"), at("det_statistic") + 6);
  EXPECT_EQ(at("det_r_thrust"), static_cast<long>(header.size()));  // the wrench detector's are not there
}

TEST(TraceSchema, EveryColumnHasOneNameAUnitEntryAndAKnownProducer) {
  const auto dir = scratch_dir();
  const io::Scenario s = io::load_scenario(source_path("configs/experiment/fto.json"), kEveryColumn);
  const sim::TraceSchema schema = io::trace_schema(io::plan_controllers(s, {}), s.simulation, s.plant);
  const std::set<std::string> producers{"clock",      "plant",   "actuators",
                                        "controller", "sensors", "disturbances"};
  std::set<std::string> names;
  for (const auto& c : schema) {
    EXPECT_TRUE(names.insert(c.name).second) << "twice: " << c.name;
    EXPECT_TRUE(producers.count(c.source)) << c.name << ": " << c.source;
  }
  const auto unit = [&](const std::string& name) {
    return std::find_if(schema.begin(), schema.end(), [&](const auto& c) { return c.name == name; })->unit;
  };
  EXPECT_EQ(unit("t"), "s");
  EXPECT_EQ(unit("vz"), "m/s");
  EXPECT_EQ(unit("wx_meas"), "rad/s");
  EXPECT_EQ(unit("u3_cmd"), "N");
  EXPECT_EQ(unit("u1_dummy"), "N");  // the paper's dummy input u' of (19)
  EXPECT_EQ(unit("dist_ty"), "N m");
  EXPECT_EQ(unit("update_us"), "us");
  EXPECT_EQ(unit("q2"), "");
}

TEST(TraceSchema, ARowWithAMissingOrAnUndeclaredValueIsRefused) {
  std::vector<double> row(3);
  sim::RowCursor full(row.data(), row.size());
  for (double v : {1.0, 2.0, 3.0}) full.put(v);
  EXPECT_NO_THROW(full.finish());
  EXPECT_THROW(full.put(4.0), std::logic_error);
  sim::RowCursor short_row(row.data(), row.size());
  short_row.put(1.0);
  EXPECT_THROW(short_row.finish(), std::logic_error);
}

// docs/trace_columns.md, rendered from the producers' tables with every optional column on.
std::string render_trace_columns_doc() {
  solver::SolverSettings every;
  every.safeguard_corrections = 1;
  every.shooting = solver::Shooting::multiple;
  every.prediction_diagnostics = true;
  every.gmres_tolerance = 0.1;
  sim::SensorSettings sensors;
  sensors.ideal = false;
  sim::SensorSettings accelerometer = sensors;
  accelerometer.has_accelerometer = true;
  const sim::TraceSchema with_accelerometer = sim::sensor_columns(accelerometer);
  sim::SensorSettings esc = accelerometer;
  esc.has_esc = true;
  const sim::TraceSchema with_esc = sim::sensor_columns(esc);
  sim::TraceSchema detector{sim::SwitchingController::switch_column()};
  for (const auto& c : sim::WrenchDetector::columns()) detector.push_back(c);
  struct Producer {
    const char* when;
    sim::TraceSchema columns;
  };
  const std::vector<Producer> producers = {
      {"always", sim::clock_columns()},
      {"always", sim::plant_state_columns()},
      {"always", sim::rotor_columns()},
      {"with `/sensors`", sim::sensor_columns(sensors)},
      {"with `/sensors/accelerometer`",
       sim::TraceSchema(with_accelerometer.begin() + static_cast<long>(sim::sensor_columns(sensors).size()),
                        with_accelerometer.end())},
      {"with `/sensors/esc`",
       sim::TraceSchema(with_esc.begin() + static_cast<long>(with_accelerometer.size()), with_esc.end())},
      {"with `/plant/disturbance`", sim::disturbance_columns(true)},
      {"C/GMRES (`fischer_burmeister` bounds: `u*_dummy` hold nu_lo, in 1/N); with corrections "
       "(`safeguard_corrections` > 0 or `method` converged) `newton_steps`, `corrected_opt_error`; with "
       "`gmres_tolerance` > 0 `gmres_iterations`; with `shooting` multiple `shooting_defect`; with "
       "`prediction_diagnostics` the last three",
       sim::cgmres_trace_columns(every, "N")},
      {"with a controller switch (Sec. 5)", {sim::SwitchingController::switch_column()}},
      {"with `/detector` (which controller flies, then the wrench detector's statistics; the oracle has "
       "none)",
       detector},
      {"with `/detector/type` `\"esc\"`, in place of the wrench detector's after `controller`",
       sim::EscDetector::columns()}};
  std::ostringstream md;
  md << "# trace.csv columns\n\n"
     << "Generated from the producers' tables (src/sim/trace_schema.hpp, src/sim/cgmres_report.cpp) by\n"
     << "`HEXMPC_UPDATE_DOCS=1 ./build/hexmpc_tests --gtest_filter=TraceSchema.*`; a test fails when this\n"
     << "file is stale. In this order, each present as the last column says. Units are SI, and us for\n"
     << "microseconds; an empty unit is a pure number.\n\n"
     << "| column | unit | producer | present |\n|---|---|---|---|\n";
  for (const auto& p : producers) {
    for (const auto& c : p.columns) {
      md << "| `" << c.name << "` | " << (c.unit.empty() ? "" : c.unit) << " | " << c.source << " | "
         << p.when << " |\n";
    }
  }
  return md.str();
}

TEST(TraceSchema, TheCommittedColumnTableIsTheSchemas) {
  const auto file = source_path("docs/trace_columns.md");
  const std::string fresh = render_trace_columns_doc();
  if (const char* update = std::getenv("HEXMPC_UPDATE_DOCS"); update && std::string(update) == "1") {
    write_file(file, fresh);
  }
  EXPECT_EQ(read_file(file), fresh)
      << "docs/trace_columns.md is stale: regenerate it with HEXMPC_UPDATE_DOCS=1 "
         "./build/hexmpc_tests --gtest_filter=TraceSchema.TheCommittedColumnTableIsTheSchemas";
}

}  // namespace
}  // namespace hexmpc::test
