// Sweep files expand into the right runs, deterministically, with stable ids.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "batch/expansion.hpp"
#include "batch/sweep_spec.hpp"
#include "io/json_reader.hpp"
#include "sweep_fixtures.hpp"

namespace hexmpc::test {
namespace {

batch::Expansion expand_text(const std::string& text) {
  return batch::expand(batch::parse_sweep_spec(io::parse_json_strict(text, "spec.json"), "spec.json", "/"));
}

std::vector<std::string> ids(const batch::Expansion& e) {
  std::vector<std::string> v;
  for (const auto& r : e.runs) v.push_back(r.id);
  return v;
}

TEST(BatchExpansion, GridCasesAndRandomAreCrossed) {
  const auto e = expand_text(open_loop_spec(R"(, "cases": [1, 2])"));
  EXPECT_EQ(e.runs.size(), 2u * 2u * 3u);  // cases x grid x samples
  const std::vector<std::string> cols{"case", "u1", "w/0", "w/1", "w/2"};
  EXPECT_EQ(e.parameter_columns, cols);
  EXPECT_EQ(e.runs[0].parameters[0], "1");
  EXPECT_EQ(e.runs[6].parameters[0], "2");
  EXPECT_EQ(e.runs[0].scenario.failure.paper_case, 1);
  EXPECT_DOUBLE_EQ((*e.runs[3].scenario.controller.open_loop.thrusts)[0], 2.7);
  // Sample k draws the same body rates in every case and grid point.
  EXPECT_EQ(e.runs[1].doc["initial_state"]["angular_velocity"],
            e.runs[7].doc["initial_state"]["angular_velocity"]);
  EXPECT_EQ(e.runs[1].doc["initial_state"]["angular_velocity"],
            e.runs[4].doc["initial_state"]["angular_velocity"]);
  EXPECT_NE(e.runs[0].doc["initial_state"]["angular_velocity"],
            e.runs[1].doc["initial_state"]["angular_velocity"]);
  const auto all = ids(e);
  std::set<std::string> unique(all.begin(), all.end());
  EXPECT_EQ(unique.size(), e.runs.size());
  for (const auto& r : e.runs) EXPECT_EQ(r.id.size(), 16u);
}

TEST(BatchExpansion, DeterministicUnderSeedAndIndependentOfAxisOrder) {
  const auto a = expand_text(open_loop_spec()), b = expand_text(open_loop_spec());
  EXPECT_EQ(ids(a), ids(b));
  for (std::size_t i = 0; i < a.runs.size(); ++i) EXPECT_EQ(a.runs[i].seed, b.runs[i].seed);
  std::string other = open_loop_spec();
  other.replace(other.find("\"seed\": 7"), 9, "\"seed\": 8");
  const auto c = expand_text(other);
  EXPECT_NE(ids(a), ids(c));
  // Two grid axes written in either order give the same set of runs, with the same ids.
  const std::string base = "\"base\": \"" + source_path("configs/hover.json").string() + "\"";
  const std::string ax1 = R"({"pointer": "/controller/thrusts/0", "values": [2.6, 2.7]})";
  const std::string ax2 = R"({"pointer": "/simulation/duration", "values": [0.1, 0.2, 0.3]})";
  const auto g1 = expand_text("{" + base + ", \"grid\": [" + ax1 + ", " + ax2 + "]}");
  const auto g2 = expand_text("{" + base + ", \"grid\": [" + ax2 + ", " + ax1 + "]}");
  auto s1 = ids(g1), s2 = ids(g2);
  EXPECT_NE(s1, s2);  // a different order ...
  std::sort(s1.begin(), s1.end());
  std::sort(s2.begin(), s2.end());
  EXPECT_EQ(s1, s2);  // ... of the same runs
}

TEST(BatchExpansion, RandomSamplesKeepTheirValuesWhenCountGrows) {
  batch::RandomAxis u;
  u.distribution = batch::Distribution::uniform;
  u.min = -2, u.max = 3;
  batch::RandomAxis lu = u;
  lu.distribution = batch::Distribution::log_uniform;
  lu.min = 1e-3, lu.max = 10;
  batch::RandomAxis n;
  n.distribution = batch::Distribution::normal;
  n.mean = 1, n.stddev = 2, n.bounded = true, n.min = 0, n.max = 1.5;
  batch::RandomAxis q;
  q.distribution = batch::Distribution::unit_quaternion;
  batch::RandomAxis ball;
  ball.distribution = batch::Distribution::uniform_ball;
  ball.radius = 3;
  double mean_q1 = 0;
  for (std::size_t k = 0; k < 2000; ++k) {
    const double x = batch::random_sample(u, 1, 0, k)[0];
    EXPECT_TRUE(x >= -2 && x < 3);
    const double y = batch::random_sample(lu, 1, 1, k)[0];
    EXPECT_TRUE(y >= 1e-3 && y <= 10);
    const double z = batch::random_sample(n, 1, 2, k)[0];
    EXPECT_TRUE(z >= 0 && z <= 1.5);
    const auto v = batch::random_sample(q, 1, 3, k);
    ASSERT_EQ(v.size(), 4u);
    EXPECT_NEAR(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3], 1.0, 1e-12);
    mean_q1 += v[1] * v[1] / 2000;
    const auto w = batch::random_sample(ball, 1, 4, k);
    ASSERT_EQ(w.size(), 3u);
    EXPECT_LE(std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), 3.0);
  }
  EXPECT_NEAR(mean_q1, 0.25, 0.03);  // E[q_i^2] = 1/4 for a uniform rotation
  // Sample 5 of 10 equals sample 5 of 20: counter-based, not sequential.
  EXPECT_EQ(batch::random_sample(u, 9, 0, 5), batch::random_sample(u, 9, 0, 5));
  EXPECT_NE(batch::random_sample(u, 9, 0, 5), batch::random_sample(u, 9, 1, 5));
}

TEST(BatchExpansion, ElementPointersReachDefaultArraysAndQuaternions) {
  const std::string text = R"({
    "base": {"failure": {"case": 1}, "controller": {"type": "cgmres"}, "initial_state": {"euler_angles": [0.1, 0, 0]}},
    "grid": [{"pointer": "/cost/state_weights/10", "values": [7]}],
    "random": {"count": 2, "axes": [{"name": "q", "pointer": "/initial_state/quaternion", "distribution": "unit_quaternion"}]}
  })";
  const auto e = expand_text(text);
  ASSERT_EQ(e.runs.size(), 2u);
  const auto& w = e.runs[0].scenario.cost.state_weights;
  EXPECT_EQ(w[10], 7.0);
  EXPECT_EQ(w[11], 25.0);  // the rest: Table 2's case 1 defaults
  EXPECT_EQ(w[2], 10.0);
  EXPECT_FALSE(e.runs[0].doc["initial_state"].contains("euler_angles"));
  EXPECT_EQ(e.parameter_columns.back(), "q/3");
}

TEST(BatchExpansion, ValuesThatAreValidOnlyTogetherCanBeSetInAnyOrder) {
  // "set" is applied key by key (in sorted order): /detector/type = "esc" before the /sensors/esc
  // it needs, and /output/trace between them, whose parent /output the base lacks (a run document
  // is parsed there only for a pointer that indexes into an array), and /initial_state/position/2, which
  // does (the pointers with an index are set after the others).
  const std::string text = R"({
    "base": {"failures": [{"time": 0.5, "rotors": [6]}], "sensors": {"accelerometer": {}},
             "detector": {"type": "wrench"}, "simulation": {"duration": 1}},
    "set": {"/detector/type": "esc", "/initial_state/position/2": -1, "/output/trace": false,
            "/sensors/esc": {"rate": 1000}}
  })";
  const auto e = expand_text(text);
  ASSERT_EQ(e.runs.size(), 1u);
  EXPECT_TRUE(e.runs[0].scenario.simulation.sensors.has_esc);
  EXPECT_FALSE(e.runs[0].scenario.output.trace);
  EXPECT_EQ(e.runs[0].scenario.initial_state.x[2], -1.0);  // an index into a default array, set last
  EXPECT_EQ(e.runs[0].scenario.initial_state.x[0], 0.0);
}

TEST(BatchExpansion, ShardsArePartition) {
  std::set<std::size_t> all;
  for (int k = 1; k <= 3; ++k)
    for (std::size_t i : batch::shard_indices(10, k, 3)) EXPECT_TRUE(all.insert(i).second);
  EXPECT_EQ(all.size(), 10u);
}

void expect_error(const std::string& text, const std::string& fragment) {
  try {
    expand_text(text);
    ADD_FAILURE() << "no error for " << text;
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(BatchSpecValidation, ErrorsNameFileAndPath) {
  const std::string base = "\"base\": \"" + source_path("configs/hover.json").string() + "\"";
  expect_error("{}", "spec.json: /base: expected a base scenario");
  expect_error("{" + base + ", \"grids\": []}", "spec.json: /grids: unknown key");
  expect_error("{" + base + ", \"grid\": [{\"pointer\": \"/a\"}]}",
               "spec.json: /grid/0/values: expected a non-empty list");
  expect_error("{" + base + ", \"grid\": [{\"pointer\": \"a\", \"values\": [1]}]}",
               "/grid/0/pointer: expected a JSON pointer");
  expect_error("{" + base + ", \"grid\": [{\"pointer\": \"/simulation/duration\", \"values\": [1, -1]}]}",
               "spec.json: /simulation/duration: expected a number > 0");
  expect_error("{" + base + ", \"grid\": [{\"pointer\": \"/simulation/duratoin\", \"values\": [1]}]}",
               "/simulation/duratoin: unknown key");
  expect_error("{" + base + ", \"grid\": [{\"pointer\": \"/simulation/duration\", \"values\": [1, 1]}]}",
               "resolve to the same scenario");
  expect_error("{" + base + ", \"random\": {\"axes\": []}}", "spec.json: /random/count: expected the number");
  expect_error("{" + base +
                   ", \"random\": {\"count\": 2, \"axes\": [{\"pointer\": \"/simulation/duration\", "
                   "\"distribution\": \"gauss\"}]}}",
               "/random/axes/0/distribution: expected one of");
  expect_error("{" + base +
                   ", \"random\": {\"count\": 2, \"axes\": [{\"pointer\": \"/simulation/duration\", "
                   "\"distribution\": \"uniform\", \"min\": 2, \"max\": 1}]}}",
               "/random/axes/0/max: expected max > min");
  expect_error("{" + base +
                   ", \"random\": {\"count\": 2, \"axes\": [{\"pointer\": \"/simulation/duration\", "
                   "\"distribution\": \"log_uniform\", \"max\": 1}]}}",
               "/random/axes/0/min: expected a number");
  expect_error("{" + base + ", \"cases\": [1, 9]}", "/cases/1: expected a failure case 1..7");
  expect_error("{" + base + ", \"grid\": [{\"pointer\": [\"/a\", \"/b\"], \"values\": [1]}]}",
               "/grid/0/name: expected a column name");
  expect_error("{\"base\": \"no-such-file.json\"}", "spec.json: /base: cannot use scenario");
  try {
    io::parse_json_strict("{\"seed\": 1, \"seed\": 2}", "spec.json");
    ADD_FAILURE();
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/seed"), std::string::npos) << e.what();
  }
}

// integer_uniform draws integers in [min, max] and writes them as integers, so an integer field
// (a disturbance seed) takes them; its bounds must be integers with max >= min.
TEST(BatchExpansion, IntegerUniformGivesIntegersAnIntegerFieldAccepts) {
  const std::string base = "\"base\": \"" + source_path("configs/hover.json").string() + "\"";
  const auto e = expand_text(
      "{" + base +
      ", \"seed\": 3, \"random\": {\"count\": 40, \"axes\": [{\"name\": \"gust_seed\", "
      "\"pointer\": \"/plant/disturbance/seed\", \"distribution\": \"integer_uniform\", "
      "\"min\": 5, \"max\": 8}, {\"pointer\": \"/plant/mass_scale\", \"distribution\": \"uniform\", "
      "\"min\": 0.9, \"max\": 1.1}]}}");
  ASSERT_EQ(e.runs.size(), 40u);
  std::set<std::uint64_t> seen;
  for (const auto& r : e.runs) {
    const auto& v = r.doc["plant"]["disturbance"]["seed"];
    ASSERT_TRUE(v.is_number_integer()) << v.dump();
    seen.insert(r.scenario.plant.disturbance.seed);
    EXPECT_EQ(r.parameters.at(r.parameters.size() - 2), std::to_string(r.scenario.plant.disturbance.seed));
  }
  EXPECT_EQ(seen, (std::set<std::uint64_t>{5, 6, 7, 8}));  // 40 draws reach every value, none outside
  expect_error("{" + base +
                   ", \"random\": {\"count\": 2, \"axes\": [{\"pointer\": \"/plant/disturbance/seed\", "
                   "\"distribution\": \"integer_uniform\", \"min\": 2.5, \"max\": 4}]}}",
               "/random/axes/0/min: expected an integer");
  expect_error("{" + base +
                   ", \"random\": {\"count\": 2, \"axes\": [{\"pointer\": \"/plant/disturbance/seed\", "
                   "\"distribution\": \"integer_uniform\", \"min\": 4, \"max\": 3}]}}",
               "/random/axes/0/max: expected max >= min");
}

// "sensor_seed": "per_run" gives each run its own sensor noise: /sensors/seed is the top 53 bits of
// the run's seed column (the same as without it), and the ids differ from those without it.
TEST(BatchExpansion, PerRunSensorSeedReachesTheSensorsAndKeepsTheIds) {
  const std::string base = R"("base": {"failure": {"case": 1}, "controller": {"type": "open_loop"},
      "simulation": {"duration": 0.1}, "sensors": {"attitude": {"rate": 100, "noise_std": 0.01}, "seed": 5}},
      "seed": 3, "grid": [{"pointer": "/simulation/duration", "values": [0.1, 0.2, 0.3]}])";
  const auto same = expand_text("{" + base + "}");
  const auto own = expand_text("{" + base + R"(, "sensor_seed": "per_run"})");
  ASSERT_EQ(own.runs.size(), 3u);
  for (std::size_t i = 0; i < own.runs.size(); ++i) EXPECT_NE(own.runs[i].id, same.runs[i].id);
  std::set<std::uint64_t> seeds;
  for (std::size_t i = 0; i < own.runs.size(); ++i) {
    EXPECT_EQ(same.runs[i].scenario.simulation.sensors.seed, 5u);  // default: the scenario's own seed
    EXPECT_EQ(own.runs[i].seed, same.runs[i].seed);
    const std::uint64_t s = own.runs[i].scenario.simulation.sensors.seed;
    EXPECT_EQ(s, own.runs[i].seed >> 11);
    EXPECT_LT(s, 1ull << 53);
    EXPECT_EQ(own.runs[i].scenario.resolved["sensors"]["seed"].get<std::uint64_t>(),
              s);  // echoed in the summary
    seeds.insert(s);
  }
  EXPECT_EQ(seeds.size(), 3u);
  // With ideal sensors there is nothing to seed: an error naming /sensor_seed.
  try {
    expand_text(R"({"base": {"controller": {"type": "open_loop"}, "simulation": {"duration": 0.1}},
                    "grid": [{"pointer": "/simulation/duration", "values": [0.1]}], "sensor_seed": "per_run"})");
    FAIL() << "per_run accepted for ideal sensors";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.path(), "/sensor_seed");
    EXPECT_NE(std::string(e.what()).find("ideal sensors"), std::string::npos) << e.what();
  }
  EXPECT_THROW(expand_text("{" + base + R"(, "sensor_seed": "random"})"), io::InputError);
}

}  // namespace
}  // namespace hexmpc::test
