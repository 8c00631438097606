// The plant process: a stand-in for the robot's driver. It integrates the generated dynamics of
// the robot at its own fine step (the spec's simulation.dt) with the plant's own parameters (the
// spec's realism spread of the nominal ones, Coulomb friction at the wheels), sends what a motion
// capture system would measure at the control rate (the pose with Gaussian noise and
// quantisation; with --velocities also the true q̇, as wheel encoders would give), and applies
// each command it receives with zero-order hold through the spec's actuators (torque–speed line,
// realism u_max). After t_final it prints the true final state as one JSON line.
//
// Pacing (README.md "Timing"): --pace lockstep (the default) waits for the command of sample k
// before integrating to k + 1, so a run is deterministic and as fast as the two processes can
// go; the controller still times its own updates. --pace realtime ticks on the wall clock and
// holds the previous command when the new one is not in by the next tick, as a driver would.
//
// --hostile mixes malformed and replayed datagrams into the stream (counted in the report by the
// reason the controller must drop them for), to check the controller's checks end to end.
//
// Exit code: 0 at t_final, 2 on a usage or socket error, 3 when the controller fell silent, 4 when
// the integration failed (non-finite or singular).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <pcdgen/actuators.hpp>
#include <pcdgen/control_step.hpp>
#include <pcdgen/realism.hpp>
#include <pcdgen/supervisors.hpp>
#include <thread>

#include "common.hpp"
#include "socket.hpp"

namespace {

using namespace robot_loop;
using Clock = std::chrono::steady_clock;

const char* const usage =
    "usage: robot_loop_plant --dir DIR [--controller pbvc|pbsc] [--t-final S] [--rate HZ] [--dt S]\n"
    "                        [--seed N] [--ideal] [--no-friction] [--velocities] [--pace lockstep|realtime]\n"
    "                        [--hostile] [--timeout S]\n"
    "  DIR: a private directory (mode 700) shared with robot_loop_controller; see README.md\n"
    "  --controller only chooses the gain set (ks) and goal of the report's phi_s and errors\n";

struct Settings {
  std::string dir;
  pcdgen::Controller controller = pcdgen::Controller::pbvc;
  double t_final = Model::default_t_final, dt = Model::default_dt;
  double rate = Model::default_control_rate > 0 ? Model::default_control_rate : 1.0 / Model::default_dt;
  unsigned seed = 1;
  bool ideal = false, no_friction = false, velocities = false, realtime = false, hostile = false;
  double timeout = 10;  // [s] lock-step: how long the controller may stay silent
};

Settings parse(int argc, char** argv) {
  Options o{argc, argv, usage};
  Settings s;
  for (; o.more(); ++o.i) {
    if (o.is("--dir"))
      s.dir = o.value();
    else if (o.is("--controller")) {
      const char* name = o.value();
      if (!parse_controller(name, s.controller)) o.fail(std::string("unknown controller '") + name + "'");
    } else if (o.is("--t-final"))
      s.t_final = o.number(0, 1e6);
    else if (o.is("--rate"))
      s.rate = o.number(1e-3, 1e6);
    else if (o.is("--dt"))
      s.dt = o.number(1e-7, 1);
    else if (o.is("--seed")) {
      const double seed = o.number(0, 4294967295.0);
      if (seed != std::floor(seed)) o.fail("--seed is a whole number");
      s.seed = static_cast<unsigned>(seed);
    } else if (o.is("--ideal"))
      s.ideal = true;
    else if (o.is("--no-friction"))
      s.no_friction = true;
    else if (o.is("--velocities"))
      s.velocities = true;
    else if (o.is("--hostile"))
      s.hostile = true;
    else if (o.is("--timeout"))
      s.timeout = o.number(1e-3, 86400);
    else if (o.is("--pace")) {
      const std::string pace = o.value();
      if (pace != "lockstep" && pace != "realtime") o.fail("--pace is lockstep or realtime");
      s.realtime = pace == "realtime";
    } else
      o.fail(std::string("unknown option ") + o.argv[o.i]);
  }
  if (s.dir.empty()) o.fail("--dir is required");
  // Bounded before anything runs: a sample count that cannot overflow or take for ever.
  if (s.t_final * s.rate > 1e8) o.fail("--t-final times --rate exceeds 1e8 samples");
  return s;
}

struct Counts {
  long commands = 0, resends = 0, late = 0, foreign = 0;
  long dropped[drop_kinds] = {};
  long injected[drop_kinds] = {};  // what --hostile sent, by the reason the controller must drop it
  long injected_duplicates = 0;
  double peak_u_applied = 0;
  long limited_samples = 0;
};

// One round of hostile datagrams before sample `good`: each breaks one check of decode_state.
void inject(DatagramSocket& socket, const StateMessage<Model::n>& good, Counts& c) {
  unsigned char b[state_bytes<Model::n>(true) + 16];
  const std::size_t size = encode_state<Model::n>(good, b);
  const auto send = [&](std::size_t bytes, Drop why) {
    if (socket.send(b, bytes)) ++c.injected[static_cast<int>(why)];
  };
  send(size - 1, Drop::size);  // truncated
  std::fill(b + size, b + size + 8, 0);
  send(size + 8, Drop::size);  // a trailing field the layout does not have
  b[0] = 'X';
  send(size, Drop::header);  // not our magic
  encode_state<Model::n>(good, b);
  b[8] |= 0x80;
  send(size, Drop::header);  // an unknown flag
  encode_state<Model::n>(good, b);
  b[6] ^= 1;
  send(size, Drop::header);  // another robot's dimension
  StateMessage<Model::n> bad = good;
  bad.q[0] = std::numeric_limits<double>::quiet_NaN();
  send(encode_state<Model::n>(bad, b), Drop::values);
  bad = good;
  bad.t = std::numeric_limits<double>::infinity();
  send(encode_state<Model::n>(bad, b), Drop::values);
  bad = good;
  bad.q[Model::n - 1] = 1e300;  // finite, but no robot's coordinate
  send(encode_state<Model::n>(bad, b), Drop::values);
}

}  // namespace

int main(int argc, char** argv) {
  const Settings s = parse(argc, argv);
  DatagramSocket socket;
  std::string error;
  if (!socket.open(s.dir, "plant.sock", "controller.sock", error)) {
    std::fprintf(stderr, "robot_loop_plant: %s\n", error.c_str());
    return 2;
  }
  const Model::Params P;  // the nominal parameters: the controller's, and the report's goal
  Model::Gains G;
  Model::controller_gains(G, pcdgen::gain_set(s.controller));
  pcdgen::RealismSettings real = s.ideal ? pcdgen::RealismSettings{} : Model::realism;
  real.seed = s.seed;
  if (s.no_friction) real.coulomb = 0;
  const Model::Params plant = real.enabled ? pcdgen::perturbed_parameters<Model>(P, real.parameter_spread, s.seed) : P;
  pcdgen::Sensor<Model> sensor(real);
  pcdgen::ActuatorBank<Model::ni> actuators(pcdgen::model_actuators<Model>(),
                                            real.enabled ? real.u_max : pcdgen::unlimited);
  const bool reapply = actuators.varies_within_sample();
  const auto w = std::make_unique<pcdgen::Workspace<Model>>();
  const auto kin = std::make_unique<Model::Kinematics>();

  pcdgen::State<Model> x;
  pcdgen::Vec<Model::n> qdot;
  Model::initial_state(P, G, x.q, qdot);
  x.v = pcdgen::shape_velocity<Model>(plant, x.q, qdot, *kin);

  const double period = 1.0 / s.rate;
  const int substeps = std::max(1, static_cast<int>(std::lround(period / s.dt)));
  const double h = period / substeps;
  const long samples = static_cast<long>(std::floor(s.t_final / period + 1e-9));
  Counts c;
  pcdgen::Vec<Model::ni> u_cmd = pcdgen::Vec<Model::ni>::Zero(), u, omega;
  std::array<bool, Model::ni> limited{};
  static unsigned char buffer[max_datagram];
  unsigned char out[state_bytes<Model::n>(true)];
  const char* ended = "t_final";
  double t_end = 0;  // the time of x
  int exit_code = 0;
  const Clock::time_point start = Clock::now();
  for (long k = 0; k <= samples; ++k) {
    StateMessage<Model::n> m;
    m.seq = static_cast<std::uint64_t>(k);
    m.t = k * period;
    m.last = k == samples;
    const pcdgen::Vec<Model::n> measured = sensor.measure(x.q);
    for (int i = 0; i < Model::n; ++i) m.q[i] = measured(i);
    if (s.velocities) {
      m.has_velocity = true;
      Model::kinematics(plant, x.q, *kin);
      pcdgen::pattern_times(kin->S, x.v, qdot);
      for (int i = 0; i < Model::n; ++i) m.qdot[i] = qdot(i);
    }
    if (s.hostile && k % 100 == 7) {
      inject(socket, m, c);
      if (k > 0) {                          // a replay of the sample before: to be answered again, not updated again
        StateMessage<Model::n> replay = m;  // well formed, with the previous number and time
        replay.seq = m.seq - 1;
        replay.t = (k - 1) * period;
        replay.last = false;
        if (socket.send(out, encode_state<Model::n>(replay, out))) ++c.injected_duplicates;
      }
    }
    const std::size_t out_size = encode_state<Model::n>(m, out);
    // Wait for this sample's command: lock-step until it comes (sending the sample again now and
    // then, for the controller that started late), real time until the next tick.
    const Clock::time_point tick =
        start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(k * period));
    const Clock::time_point deadline =
        s.realtime
            ? tick + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period))
            : Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s.timeout));
    if (s.realtime) std::this_thread::sleep_until(tick);
    bool sent = socket.send(out, out_size), answered = false;
    Clock::time_point resend = Clock::now() + std::chrono::milliseconds(100);
    while (!answered) {
      const Clock::time_point now = Clock::now();
      if (now >= deadline) break;
      if (!s.realtime && (now >= resend || !sent)) {
        if (sent) ++c.resends;
        sent = socket.send(out, out_size);
        resend = now + std::chrono::milliseconds(sent ? 100 : 5);  // not bound yet: look again soon
      }
      const Clock::time_point until = s.realtime ? deadline : std::min(deadline, resend);
      const int wait_ms = static_cast<int>(
          std::max<long>(0, std::chrono::duration_cast<std::chrono::milliseconds>(until - now).count() + 1));
      std::size_t size = 0;
      const Received r = socket.receive(buffer, sizeof buffer, wait_ms, size, c.foreign);
      if (r == Received::error) {
        std::perror("robot_loop_plant: receive");
        return 2;
      }
      if (r != Received::datagram) continue;
      CommandMessage<Model::ni> cmd;
      if (const Drop d = decode_command<Model::ni>(buffer, size, cmd); d != Drop::none) {
        ++c.dropped[static_cast<int>(d)];
        continue;
      }
      if (cmd.seq != m.seq) {
        ++c.dropped[static_cast<int>(Drop::stale)];  // an answer to a replay, or too late
        continue;
      }
      for (int i = 0; i < Model::ni; ++i) u_cmd(i) = cmd.u[i];
      ++c.commands;
      answered = true;
    }
    if (!answered) {
      if (!s.realtime) {
        ended = "controller silent";
        exit_code = 3;
        break;
      }
      ++c.late;  // real time: the previous command is held over this sample
    }
    if (m.last) break;
    // Zero-order hold of the command over the sample, through the actuators at the plant's speed.
    actuators.command(u_cmd);
    unsigned status = pcdgen::status_ok;
    bool any_limited = false;
    for (int j = 0; j < substeps; ++j) {
      if (j == 0 || reapply) {
        pcdgen::joint_velocities<Model>(plant, x.q, x.v, *w, omega);
        actuators.apply(omega, u, limited);
        for (int i = 0; i < Model::ni; ++i) any_limited |= limited[i];
        c.peak_u_applied = std::max(c.peak_u_applied, u.cwiseAbs().maxCoeff());
      }
      status |= pcdgen::plant_rk4_step<Model>(plant, real, x.q, x.v, u, h, *w);
      actuators.advance(h);
      if ((status & (pcdgen::status_non_finite | pcdgen::status_singular_inertia)) || !x.q.allFinite() ||
          !x.v.allFinite())
        break;
    }
    c.limited_samples += any_limited;
    t_end = (k + 1) * period;
    if ((status & (pcdgen::status_non_finite | pcdgen::status_singular_inertia)) || !x.q.allFinite() ||
        !x.v.allFinite()) {
      ended = "integration failed";
      exit_code = 4;
      break;
    }
  }

  // The truth at the end, against the spec's goal (what `pcdgen simulate` reports as phi_s_final
  // and error_final): the formation's ϕs and distance from its minimisers, and the shape's error
  // from the controller's final target.
  const auto scratch = std::make_unique<pcdgen::DistanceScratch<Model>>();
  pcdgen::evaluate_terms<Model>(plant, x.q, x.v, *w);
  const pcdgen::Measures truth = pcdgen::measure<Model>(plant, G, x.q, x.v, *w);
  const double error_s = pcdgen::potential_error<Model>(P, G, x.q, *scratch);
  pcdgen::Vec<Model::n> target_pbvc, target_pbsc;
  Model::targets(P, G, target_pbvc, target_pbsc);
  const pcdgen::Vec<Model::n>& target = pcdgen::pbvc_supervised(s.controller) ? target_pbvc : target_pbsc;
  double er2 = 0;
  for (int i = 0; i < Model::nr; ++i) {
    const double e = pcdgen::shape_error<Model>(x.q, i, target(Model::ns + i));
    er2 += e * e;
  }
  std::string q_final, injected, dropped;
  for (int i = 0; i < Model::n; ++i) q_final += (i ? ", " : "") + json_number(x.q(i));
  for (int k = 1; k < drop_kinds; ++k) {
    const std::string key = std::string(k > 1 ? ", \"" : "\"") + drop_name(static_cast<Drop>(k)) + "\": ";
    injected += key + std::to_string(c.injected[k]);
    dropped += key + std::to_string(c.dropped[k] + (static_cast<Drop>(k) == Drop::sender ? c.foreign : 0));
  }
  std::printf(
      "{\"system\": \"%s\", \"ended\": \"%s\", \"t_end\": %s, \"realism\": %s, \"seed\": %u, \"pace\": \"%s\", "
      "\"phi_s\": %s, \"kappa_s\": %s, \"error_s\": %s, \"error_r\": %s, \"error\": %s, \"q\": [%s], "
      "\"commands\": %ld, \"resends\": %ld, \"late_commands\": %ld, \"limited_samples\": %ld, "
      "\"peak_u_applied\": %s, \"dropped\": {%s}, \"injected\": {%s}, \"injected_duplicates\": %ld}\n",
      Model::name, ended, json_number(t_end).c_str(), real.enabled ? "true" : "false", s.seed,
      s.realtime ? "realtime" : "lockstep", json_number(truth.phi_s).c_str(), json_number(truth.kappa_s).c_str(),
      json_number(error_s).c_str(), json_number(std::sqrt(er2)).c_str(),
      json_number(std::sqrt(error_s * error_s + er2)).c_str(), q_final.c_str(), c.commands, c.resends, c.late,
      c.limited_samples, json_number(c.peak_u_applied).c_str(), dropped.c_str(), injected.c_str(),
      c.injected_duplicates);
  std::fflush(stdout);
  return exit_code;
}
