// The controller process: what would run on the robot's computer. It knows the robot only through
// the datagrams it receives (sequence number, time, measured q, and q̇ when the driver sends it)
// and acts on it only through the commands it sends back. pcdgen::ControlLoop does the control;
// this file is the I/O around it and the bookkeeping a deployment needs: the update's wall-clock
// latency against the control period, refused updates, dropped datagrams.
//
// At the end (the plant's last sample, an idle timeout, or SIGINT/SIGTERM) it prints one JSON
// line (README.md "The summary") and exits 0 when the controller's stopping rule fired, 1 when it
// did not, 2 on a usage or socket error.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <pcdgen/controller.hpp>

#include "common.hpp"
#include "socket.hpp"

namespace {

using namespace robot_loop;
using Clock = std::chrono::steady_clock;
using Loop = pcdgen::ControlLoop<Model>;

volatile sig_atomic_t interrupted = 0;
void on_signal(int) { interrupted = 1; }

const char* const usage =
    "usage: robot_loop_controller --dir DIR [--controller pbvc|pbsc] [--rate HZ] [--filter-hz HZ] [--no-limit]\n"
    "                             [--start-timeout S] [--idle-timeout S]\n"
    "  DIR: a private directory (mode 700) shared with robot_loop_plant; see README.md\n";

struct Settings {
  std::string dir;
  pcdgen::Controller controller = pcdgen::Controller::pbvc;
  double rate = Model::default_control_rate > 0 ? Model::default_control_rate : 1.0 / Model::default_dt;
  double filter_hz = Model::realism.velocity_filter_hz;  // the spec's, for the pose-only update
  bool limit = true;  // clip u to the actuators' range at the measured speed (Config::limit_commands)
  double start_timeout = 30, idle_timeout = 5;  // [s] of wall-clock silence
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
    } else if (o.is("--rate"))
      s.rate = o.number(1e-3, 1e6);
    else if (o.is("--filter-hz"))
      s.filter_hz = o.number(0, 1e6);
    else if (o.is("--no-limit"))
      s.limit = false;
    else if (o.is("--start-timeout"))
      s.start_timeout = o.number(1e-3, 86400);
    else if (o.is("--idle-timeout"))
      s.idle_timeout = o.number(1e-3, 86400);
    else
      o.fail(std::string("unknown option ") + o.argv[o.i]);
  }
  if (s.dir.empty()) o.fail("--dir is required");
  return s;
}

struct Statistics {
  long updates = 0, refused = 0, limited = 0, residual = 0, missed_deadlines = 0, duplicates = 0, foreign = 0;
  long dropped[drop_kinds] = {};
  double max_latency = 0, total_latency = 0, peak_u = 0;
  unsigned first_refusal = 0;
  const char* ended = "plant";
};

void print_summary(const Settings& s, const Loop& loop, const Statistics& st) {
  const auto& G = loop.gains();
  const double stop_phi = pcdgen::pbvc_supervised(s.controller) ? G.pbvc_stop.phi : G.pbsc_stop.phi;
  const bool ran = st.updates > st.refused;  // phi_s and sigma are those of a computed update
  std::string dropped;
  for (int k = 1; k < drop_kinds; ++k)
    dropped += std::string(k > 1 ? ", " : "") + "\"" + drop_name(static_cast<Drop>(k)) +
               "\": " + std::to_string(st.dropped[k] + (static_cast<Drop>(k) == Drop::sender ? st.foreign : 0));
  std::printf(
      "{\"system\": \"%s\", \"controller\": \"%s\", \"converged\": %s, \"t_stop\": %s, \"phi_s\": %s, "
      "\"stop_phi\": %s, \"sigma\": %d, \"updates\": %ld, \"refused_updates\": %ld, \"first_refusal\": \"%s\", "
      "\"limited_updates\": %ld, \"residual_updates\": %ld, \"peak_u\": %s, \"period_s\": %s, "
      "\"missed_deadlines\": %ld, \"max_update_latency_s\": %s, \"mean_update_latency_s\": %s, "
      "\"duplicates\": %ld, \"dropped\": {%s}, \"ended\": \"%s\"}\n",
      Model::name, controller_name(s.controller), loop.stopped() ? "true" : "false",
      loop.stopped() ? json_number(loop.t_stop()).c_str() : "null", ran ? json_number(loop.phi_s()).c_str() : "null",
      json_number(stop_phi).c_str(), ran ? loop.sigma() : 0, st.updates, st.refused,
      pcdgen::control_status_text(st.first_refusal), st.limited, st.residual, json_number(st.peak_u).c_str(),
      json_number(1.0 / s.rate).c_str(), st.missed_deadlines, json_number(st.max_latency).c_str(),
      json_number(st.updates ? st.total_latency / st.updates : 0).c_str(), st.duplicates, dropped.c_str(), st.ended);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const Settings s = parse(argc, argv);
  struct sigaction sa {};
  sa.sa_handler = on_signal;  // no SA_RESTART: poll() returns EINTR and the loop ends cleanly
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  DatagramSocket socket;
  std::string error;
  if (!socket.open(s.dir, "controller.sock", "plant.sock", error)) {
    std::fprintf(stderr, "robot_loop_controller: %s\n", error.c_str());
    return 2;
  }
  // The loop holds every scratch matrix by value (controller.hpp): on the heap, not main's stack.
  const auto loop = std::make_unique<Loop>();
  Loop::Config config;
  config.controller = s.controller;
  config.period = 1.0 / s.rate;
  config.velocity_filter_hz = s.filter_hz;
  config.limit_commands = s.limit;
  loop->configure(config);

  Statistics st;
  static unsigned char buffer[max_datagram];
  unsigned char reply[command_bytes<Model::ni>()];
  std::size_t reply_size = 0;
  bool started = false;    // a state was answered: the idle timeout applies from then on
  bool have_last = false;  // an update was accepted: last_seq and `reply` hold it
  std::uint64_t last_seq = 0;
  StateMessage<Model::n> m;
  pcdgen::Vec<Model::n> q, qdot;
  pcdgen::Vec<Model::ni> u;
  for (;;) {
    if (interrupted) {
      st.ended = "signal";
      break;
    }
    const double wait_s = started ? s.idle_timeout : s.start_timeout;
    std::size_t size = 0;
    const Received r = socket.receive(buffer, sizeof buffer, static_cast<int>(wait_s * 1000), size, st.foreign);
    if (r == Received::interrupted) continue;
    if (r == Received::timeout) {
      st.ended = "timeout";
      break;
    }
    if (r == Received::error) {
      std::perror("robot_loop_controller: receive");
      st.ended = "socket error";
      break;
    }
    const Clock::time_point received = Clock::now();
    if (const Drop d = decode_state<Model::n>(buffer, size, m); d != Drop::none) {
      ++st.dropped[static_cast<int>(d)];
      continue;
    }
    if (have_last && m.seq == last_seq) {
      // The driver sent the sample again (its answer was late or lost): the same answer, without
      // a second update at one time, which the loop would refuse as time not moving on.
      ++st.duplicates;
      socket.send(reply, reply_size);
      continue;
    }
    if (have_last && m.seq < last_seq) {
      ++st.dropped[static_cast<int>(Drop::stale)];  // older than one already answered
      continue;
    }
    for (int i = 0; i < Model::n; ++i) q(i) = m.q[i], qdot(i) = m.qdot[i];
    unsigned status;
    if (!loop->active()) {
      // Started at the first measurement; q̇ zero when the driver does not send it (the robot at
      // rest), as the pose-only update's first difference assumes.
      if (!m.has_velocity) qdot.setZero();
      status = loop->activate(m.t, q, qdot);
      if (status != pcdgen::control_ok) u.setZero();
    }
    if (loop->active()) status = m.has_velocity ? loop->update(m.t, q, qdot, u) : loop->update(m.t, q, u);
    CommandMessage<Model::ni> c;
    c.seq = m.seq;
    c.t = m.t;
    c.status = status;
    for (int i = 0; i < Model::ni; ++i) c.u[i] = u(i);  // zero after a refusal (controller.hpp)
    reply_size = encode_command<Model::ni>(c, reply);
    socket.send(reply, reply_size);  // a full queue loses this one; the driver holds or asks again
    const double latency = std::chrono::duration<double>(Clock::now() - received).count();
    started = true;
    ++st.updates;
    if (status & pcdgen::control_refused) {
      // Not remembered as answered: a refused datagram (a time jump, say) must not make the
      // driver's next ones look stale.
      if (st.refused++ == 0) st.first_refusal = status;
    } else {
      have_last = true;
      last_seq = m.seq;
    }
    st.limited += (status & pcdgen::control_limited) != 0;
    st.residual += (status & pcdgen::control_residual) != 0;
    st.peak_u = std::max(st.peak_u, u.cwiseAbs().maxCoeff());
    st.max_latency = std::max(st.max_latency, latency);
    st.total_latency += latency;
    st.missed_deadlines += latency > config.period;
    if (m.last) break;
  }
  print_summary(s, *loop, st);
  return loop->stopped() ? 0 : 1;
}
