// A closed loop through tight actuators (tests/generated_code/specs/vertical_coin_actuated.yaml,
// generated at build time): the generated constants are the spec's, the applied input never
// leaves the torque–speed envelope at any logged sample, the run summary's peaks are those of the
// CSV, and the delay and lag act on the commanded input. The envelope is written out here from
// the documented formulas rather than taken from the runtime.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <pcdgen/simulation.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "vertical_coin_actuated/vertical_coin_actuated.hpp"

namespace {

using Model = pcdgen_sys_vertical_coin_actuated::Model;

struct Csv {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& name) const { return rows[row][column.at(name)]; }
};

struct RunResult {
  pcdgen::SimulationSummary summary;
  Csv csv;
};

RunResult run(pcdgen::Controller controller, bool actuators = true) {
  const Model::Params P;
  Model::Gains G;
  Model::controller_gains(G, controller == pcdgen::Controller::pbvc ? 0 : 1);
  pcdgen::SimulationSettings s;
  s.controller = controller;
  s.t_final = Model::default_t_final;
  s.dt = Model::default_dt;
  s.control_period = 1.0 / Model::default_control_rate;
  s.pbsc = G.pbsc_thresholds;
  s.actuators = actuators;
  pcdgen::State<Model> x;
  pcdgen::Vec<Model::n> dq0;
  Model::initial_state(P, G, x.q, dq0);
  x.v.setZero();
  std::FILE* f = std::tmpfile();
  RunResult r;
  {
    const pcdgen::CsvLogger<Model> log(f);
    r.summary = pcdgen::simulate<Model>(P, G, x, s, log);
  }
  std::rewind(f);
  std::string text;
  char buffer[4096];
  for (std::size_t got; (got = std::fread(buffer, 1, sizeof buffer, f)) > 0;) text.append(buffer, got);
  std::fclose(f);
  std::istringstream in(text);
  std::string line, cell;
  std::getline(in, line);
  std::istringstream header(line);
  for (std::size_t i = 0; std::getline(header, cell, ','); ++i) r.csv.column[cell] = i;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::vector<double> row;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    r.csv.rows.push_back(row);
  }
  return r;
}

TEST(actuated_closed_loop, GeneratedConstantsAreTheSpecs) {
  const pcdgen::Actuator& roll = Model::actuators[0];
  EXPECT_EQ(roll.torque_limit, 8.0);
  EXPECT_EQ(roll.gear_ratio, 10.0);
  EXPECT_EQ(roll.stall_torque, 1.2);
  EXPECT_EQ(roll.no_load_speed, 20.0);
  EXPECT_EQ(roll.lag, 0.02);
  EXPECT_EQ(roll.delay, 2);
  const pcdgen::Actuator& steer = Model::actuators[1];
  EXPECT_EQ(steer.torque_limit, 3.0);
  EXPECT_EQ(steer.gear_ratio, 1.0);
  EXPECT_EQ(steer.stall_torque, pcdgen::unlimited);
  EXPECT_EQ(steer.no_load_speed, pcdgen::unlimited);
  EXPECT_EQ(steer.delay, 1);
}

void expect_within_envelope_and_summary(const RunResult& r) {
  ASSERT_EQ(r.summary.status, pcdgen::status_ok);
  ASSERT_EQ(static_cast<int>(r.csv.rows.size()), r.summary.samples);
  ASSERT_EQ(r.summary.inputs.size(), 2u);
  for (int i = 0; i < Model::ni; ++i) {
    const std::string name = Model::input_names[i];
    const pcdgen::Actuator& a = Model::actuators[i];
    double peak_cmd = 0, peak_u = 0, peak_speed = 0;
    for (std::size_t k = 0; k < r.csv.rows.size(); ++k) {
      const double u = r.csv.at(k, name), omega = r.csv.at(k, "omega_" + name);
      // CSV values carry 10 significant digits.
      const double slope =
          std::isfinite(a.no_load_speed) ? a.gear_ratio * a.gear_ratio * a.stall_torque / a.no_load_speed : 0;
      const double tol = 1e-8 * (1 + std::abs(u)) + 1e-8 * slope * (1 + std::abs(omega));
      ASSERT_LE(std::abs(u), a.torque_limit + tol) << name << " at t = " << r.csv.at(k, "t");
      if (std::isfinite(a.stall_torque)) {
        const double peak = a.gear_ratio * a.stall_torque;
        const double forward = std::max(0.0, peak * (1 - a.gear_ratio * std::abs(omega) / a.no_load_speed));
        ASSERT_LE(std::abs(u), (u * omega > 0 ? forward : peak) + tol)
            << name << " at t = " << r.csv.at(k, "t") << ", omega = " << omega;
      }
      peak_cmd = std::max(peak_cmd, std::abs(r.csv.at(k, "u_cmd_" + name)));
      peak_u = std::max(peak_u, std::abs(u));
      peak_speed = std::max(peak_speed, std::abs(a.gear_ratio * omega));
    }
    const pcdgen::InputSummary& s = r.summary.inputs[i];
    EXPECT_NEAR(s.peak_u_cmd, peak_cmd, 1e-9 * (1 + peak_cmd)) << name;
    EXPECT_NEAR(s.peak_u, peak_u, 1e-9 * (1 + peak_u)) << name;
    EXPECT_NEAR(s.peak_speed, peak_speed, 1e-9 * (1 + peak_speed)) << name;
    EXPECT_LE(s.peak_u, a.torque_limit) << name;
    EXPECT_GT(s.peak_u_cmd, s.peak_u) << name << ": the limits should bind in this spec";
    EXPECT_GT(s.limited_fraction, 0.0) << name;
    EXPECT_LE(s.limited_fraction, 1.0) << name;
  }
  // The speed limit binds: somewhere the roll torque is cut below the torque limit while driving.
  bool cut_by_speed = false;
  for (std::size_t k = 0; k < r.csv.rows.size(); ++k) {
    const double u = r.csv.at(k, "u_roll"), cmd = r.csv.at(k, "u_cmd_u_roll"), omega = r.csv.at(k, "omega_u_roll");
    cut_by_speed |= u * omega > 0 && std::abs(u) < 8 - 1e-6 && std::abs(cmd) > std::abs(u) + 1e-3;
  }
  EXPECT_TRUE(cut_by_speed) << "no sample where the torque-speed line limited u_roll";
}

TEST(actuated_closed_loop, PbvcAppliedInputStaysInTheEnvelope) {
  expect_within_envelope_and_summary(run(pcdgen::Controller::pbvc));
}

TEST(actuated_closed_loop, PbscAppliedInputStaysInTheEnvelope) {
  expect_within_envelope_and_summary(run(pcdgen::Controller::pbsc));
}

// u_steer has delay 1 and a 10 ms lag at 100 Hz: its first applied sample is 0 (nothing has
// arrived yet), and at the next one the lag has moved exp(-1) of the way from 0 … clipped to 3.
TEST(actuated_closed_loop, DelayAndLagActOnTheCommand) {
  const RunResult r = run(pcdgen::Controller::pbvc);
  EXPECT_EQ(r.csv.at(0, "u_steer"), 0.0);
  EXPECT_EQ(r.csv.at(1, "u_steer"), 0.0);  // the lag starts from 0 once the first command arrives
  const double first = r.csv.at(0, "u_cmd_u_steer");
  const double expected = std::clamp(first * (1 - std::exp(-1.0)), -3.0, 3.0);
  EXPECT_NEAR(r.csv.at(2, "u_steer"), expected, 1e-8 * (1 + std::abs(expected)));
}

// Without the actuators (settings.actuators = false) the applied input is the commanded one.
TEST(actuated_closed_loop, IdealActuatorsApplyTheCommand) {
  const RunResult r = run(pcdgen::Controller::pbvc, false);
  ASSERT_EQ(r.summary.status, pcdgen::status_ok);
  for (std::size_t k = 0; k < r.csv.rows.size(); ++k)
    for (const char* name : Model::input_names) ASSERT_EQ(r.csv.at(k, name), r.csv.at(k, std::string("u_cmd_") + name));
  for (const auto& in : r.summary.inputs) EXPECT_EQ(in.limited_fraction, 0.0);
}

}  // namespace
