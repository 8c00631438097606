// The traction-limited command (ControlLoop::Config::traction_margin, runtime/pcdgen/
// traction_limit.hpp) against computations written here, from the generated Model::traction()
// and the full reduced dynamics (not the controller's quadratic):
//   - at a state where the raw command needs more than μN, the scaled command is c·u with c the
//     largest scale within margin·μN found by bisection on c, the binding contact at margin·μN to
//     round-off and every other within it;
//   - a command within traction is returned bit for bit, and with the option off the command is
//     the controller's law as control_step() gives it, bit for bit;
//   - a state whose own need exceeds μN at any scale is flagged, and the scale is the least
//     excess over a dense grid of c;
//   - the closed loop on the ideal plant with the option has no sample beyond μN;
//   - the simulator's option: --traction-limit alone, =MARGIN, its range, a model without contacts,
//     and the spec's traction.command_margin as the default of the option and of ControlLoop::Config.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "hopping_robot/hopping_robot.hpp"
#include "pcdgen/simulator_options.hpp"
#include "vertical_coin/vertical_coin.hpp"
#include "wmr/wmr.hpp"
#include "wmr_formation4/wmr_formation4.hpp"

namespace {

using pcdgen::Vec;
using Coin = pcdgen_sys_vertical_coin::Model;
using Formation = pcdgen_sys_wmr_formation4::Model;
using Wmr = pcdgen_sys_wmr::Model;

// Per contact |F|/(μN) of input u at (q, v), from the full reduced dynamics and Model::traction().
template <class Model>
Vec<Model::contact_count> ratios(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                                 const Vec<Model::ni>& u) {
  pcdgen::Workspace<Model> w;
  Vec<Model::n> dq;
  Vec<Model::nv> dv;
  EXPECT_EQ(pcdgen::reduced_dynamics<Model>(P, q, v, u, dq, dv, w), pcdgen::status_ok);
  Vec<Model::contact_count> force2, normal, out;
  Model::traction(P, q, v, dv, u, force2, normal);
  for (int k = 0; k < Model::contact_count; ++k) out(k) = std::sqrt(force2(k)) / (Model::contact_mu[k] * normal(k));
  return out;
}

// The largest c in [0, 1] with every ratio of c·u ≤ margin, by bisection (the ratios at c = 0 within).
template <class Model>
double bisected_scale(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                      const Vec<Model::ni>& u, double margin) {
  double lo = 0, hi = 1;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ratios<Model>(P, q, v, Vec<Model::ni>(mid * u)).maxCoeff() <= margin ? lo : hi) = mid;
  }
  return lo;
}

// SᵀB and Sᵀ(τ0 − ∂V/∂q) at (q, v), dense, from the generated terms (eq. 12).
template <class Model>
struct Generalized {
  Eigen::Matrix<double, Model::nv, Model::ni> StB;
  Vec<Model::nv> f0;
  Generalized(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v) {
    const auto w = std::make_unique<pcdgen::Workspace<Model>>();
    pcdgen::evaluate_terms<Model>(P, q, v, *w);
    for (int j = 0; j < Model::ni; ++j) {
      Vec<Model::nv> column;
      pcdgen::pattern_times(w->StB, Vec<Model::ni>::Unit(j).eval(), column);
      StB.col(j) = column;
    }
    f0 = w->f0;
  }
  Vec<Model::nv> force(const Vec<Model::ni>& u) const { return StB * u + f0; }  // [us; ur] that u realises
  // The u realising [us; ur] (SᵀB square here), by Eigen's dense LU, not the generated allocation.
  Vec<Model::ni> input(const Vec<Model::nv>& f) const { return StB.fullPivLu().solve(f - f0); }
};

// The largest c in [0, 1] with every ratio of u_s + c·(u − u_s) ≤ margin, by bisection.
template <class Model>
double bisected_share(const typename Model::Params& P, const Vec<Model::n>& q, const Vec<Model::nv>& v,
                      const Vec<Model::ni>& us_part, const Vec<Model::ni>& u, double margin) {
  double lo = 0, hi = 1;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ratios<Model>(P, q, v, Vec<Model::ni>(us_part + mid * (u - us_part))).maxCoeff() <= margin ? lo : hi) = mid;
  }
  return lo;
}

template <class Model>
struct Loops {
  std::unique_ptr<pcdgen::ControlLoop<Model>> off = std::make_unique<pcdgen::ControlLoop<Model>>(),
                                              on = std::make_unique<pcdgen::ControlLoop<Model>>();
  Loops(pcdgen::Controller controller, double margin, bool limit = true) {
    typename pcdgen::ControlLoop<Model>::Config c;
    c.controller = controller;
    c.limit_commands = limit;
    c.traction_margin = 0;  // the default is the spec's traction.command_margin
    off->configure(c);
    c.traction_margin = margin;
    on->configure(c);
  }
  // Both loops' first update at (q, q̇).
  void update(const Vec<Model::n>& q, const Vec<Model::n>& qdot, Vec<Model::ni>& u_off, Vec<Model::ni>& u_on,
              unsigned& status_on) {
    ASSERT_EQ(off->activate(0, q, qdot), pcdgen::control_ok);
    ASSERT_EQ(on->activate(0, q, qdot), pcdgen::control_ok);
    EXPECT_EQ(off->update(0, q, qdot, u_off) & pcdgen::control_refused, 0u);
    status_on = on->update(0, q, qdot, u_on);
    EXPECT_EQ(status_on & pcdgen::control_refused, 0u);
  }
};

// At the start the formation's command needs more than μN (robot 3's wheels ask for more than
// their motors' 0.92 N m). Where its s-loop's share alone is within margin·μN, the command is the
// one whose generalized force is [us; c·ur] (us whole, eq. 19; the r-loop's scaled), with c the
// largest such scale, found here by bisection on the inputs that realise it (Eigen's LU of SᵀB,
// not the generated allocation); at a margin that the s-loop alone exceeds, the whole command c·u.
TEST(TractionLimit, FormationStartKeepsTheSLoopAndScalesTheRLoopToTheBindingContact) {
  const Formation::Params P;
  int r_loop_scaled = 0, whole_scaled = 0;
  for (const auto controller : {pcdgen::Controller::pbvc, pcdgen::Controller::pbsc}) {
    for (const double margin : {1.0, 0.9, 0.5, 0.3}) {
      Loops<Formation> loops(controller, margin, /*limit=*/false);
      Vec<Formation::n> q, qdot;
      Formation::initial_state(P, loops.off->gains(), q, qdot);
      Vec<Formation::ni> u_off, u_on;
      unsigned status = 0;
      loops.update(q, qdot, u_off, u_on, status);
      const Vec<Formation::nv> v = loops.on->velocity();
      ASSERT_GT(ratios<Formation>(P, q, v, u_off).maxCoeff(), 1.0);
      const Generalized<Formation> g(P, q, v);
      Vec<Formation::nv> f_s = g.force(u_off);
      const Vec<Formation::nu> us = loops.on->output().us;
      for (int i = 0; i < Formation::nu; ++i) ASSERT_NEAR(f_s(i), us(i), 1e-12 * (1 + std::abs(us(i))));
      f_s.tail<Formation::nr>().setZero();  // the s-loop alone
      const Vec<Formation::ni> us_part = g.input(f_s);
      EXPECT_NE(status & pcdgen::control_traction_scaled, 0u);
      EXPECT_EQ(status & pcdgen::control_traction_infeasible, 0u);
      const double c = loops.on->traction_scale();
      ASSERT_LT(c, 1.0);
      if (ratios<Formation>(P, q, v, us_part).maxCoeff() <= margin) {  // the r-loop is what is scaled
        ++r_loop_scaled;
        EXPECT_TRUE(loops.on->traction_r_loop_only());
        EXPECT_NEAR(c, bisected_share<Formation>(P, q, v, us_part, u_off, margin), 1e-9);
        // The applied command's generalized force: us whole, c times the r-loop's.
        const Vec<Formation::nv> f_on = g.force(u_on), f_off = g.force(u_off);
        for (int i = 0; i < Formation::nu; ++i) EXPECT_NEAR(f_on(i), us(i), 1e-12 * (1 + std::abs(us(i)))) << i;
        for (int i = Formation::nu; i < Formation::nv; ++i)
          EXPECT_NEAR(f_on(i), c * f_off(i), 1e-12 * (1 + std::abs(f_off(i)))) << i;
      } else {  // the s-loop alone exceeds margin·μN: the whole command is scaled, its direction kept
        ++whole_scaled;
        EXPECT_FALSE(loops.on->traction_r_loop_only());
        for (int i = 0; i < Formation::ni; ++i) EXPECT_NEAR(u_on(i), c * u_off(i), 1e-15 * std::abs(u_off(i)) + 1e-300);
        EXPECT_NEAR(c, bisected_scale<Formation>(P, q, v, u_off, margin), 1e-9);
      }
      const Vec<Formation::contact_count> r = ratios<Formation>(P, q, v, u_on);
      EXPECT_NEAR(r.maxCoeff(), margin, 1e-9 * margin);
      for (int k = 0; k < Formation::contact_count; ++k) EXPECT_LE(r(k), margin * (1 + 1e-9)) << k;
      EXPECT_NEAR(loops.on->traction_ratio(), r.maxCoeff(), 1e-9);
    }
  }
  EXPECT_GT(r_loop_scaled, 0);
  EXPECT_GT(whole_scaled, 0);
}

// The coin from its q0: its command needs friction, within μN.
TEST(TractionLimit, CommandWithinTractionIsUnchangedBitForBit) {
  const Coin::Params P;
  Loops<Coin> loops(pcdgen::Controller::pbvc, 1.0);
  Vec<Coin::n> q, qdot;
  Coin::initial_state(P, loops.off->gains(), q, qdot);
  Vec<Coin::ni> u_off, u_on;
  unsigned status = 0;
  loops.update(q, qdot, u_off, u_on, status);
  const double need = ratios<Coin>(P, q, loops.on->velocity(), u_off).maxCoeff();
  ASSERT_GT(need, 0.1);  // a command that does need force
  ASSERT_LT(need, 1.0);
  EXPECT_EQ(loops.on->traction_scale(), 1.0);
  EXPECT_EQ(status & (pcdgen::control_traction_scaled | pcdgen::control_traction_infeasible), 0u);
  for (int i = 0; i < Coin::ni; ++i) EXPECT_EQ(u_on(i), u_off(i)) << i;
  EXPECT_NEAR(loops.on->traction_ratio(), need, 1e-12);
  // Below that need the same state is scaled, to the margin.
  Loops<Coin> tight(pcdgen::Controller::pbvc, 0.5 * need);
  tight.update(q, qdot, u_off, u_on, status);
  EXPECT_NEAR(tight.on->traction_scale(), bisected_scale<Coin>(P, q, tight.on->velocity(), u_off, 0.5 * need), 1e-9);
  EXPECT_NEAR(ratios<Coin>(P, q, tight.on->velocity(), u_on).maxCoeff(), 0.5 * need, 1e-9);
}

TEST(TractionLimit, OffIsTheControllersLawBitForBit) {
  const Formation::Params P;
  for (const auto controller : {pcdgen::Controller::pbvc, pcdgen::Controller::pbsc}) {
    Loops<Formation> loops(controller, 0.0, /*limit=*/false);
    Vec<Formation::n> q, qdot;
    Formation::initial_state(P, loops.off->gains(), q, qdot);
    Vec<Formation::ni> u_off, u_on;
    unsigned status = 0;
    loops.update(q, qdot, u_off, u_on, status);
    // control_step() by itself, from the same state and a controller state started as activate() does.
    const auto cs = std::make_unique<pcdgen::ControllerState<Formation>>();
    const auto w = std::make_unique<pcdgen::Workspace<Formation>>();
    cs->pbsc.settings = loops.off->config().thresholds;
    cs->period = loops.off->config().period;
    Formation::targets(P, loops.off->gains(), cs->target_pbvc, cs->target_pbsc);
    cs->pbsc.start(P, loops.off->gains(), q);
    pcdgen::State<Formation> x;
    x.q = q;
    x.v = loops.off->velocity();
    pcdgen::SampleRow<Formation> row{};
    pcdgen::control_step<Formation>(P, loops.off->gains(), controller, 0, x, *w, *cs, row);
    for (int i = 0; i < Formation::ni; ++i) {
      EXPECT_EQ(u_off(i), row.c.u(i)) << i;
      EXPECT_EQ(u_on(i), row.c.u(i)) << i;
    }
    EXPECT_EQ(loops.on->traction_scale(), 1.0);
    EXPECT_EQ(status & (pcdgen::control_traction_scaled | pcdgen::control_traction_infeasible), 0u);
  }
}

// A fast spin of the rolling coin: its centre turns at ν ω, which needs m ρ |v0 v1| of friction
// before any input acts; at margin below that need no scale suffices.
TEST(TractionLimit, StateBeyondTractionAtEveryScaleIsFlagged) {
  const Coin::Params P;
  Loops<Coin> loops(pcdgen::Controller::pbvc, 0.3);
  Vec<Coin::n> q, qdot;
  Coin::initial_state(P, loops.off->gains(), q, qdot);
  Coin::Kinematics k;
  Vec<Coin::nv> v0 = Vec<Coin::nv>::Zero();
  v0(0) = 12, v0(1) = 3;  // ν (roll rate) and the heading's rate
  Coin::kinematics(P, q, k);
  pcdgen::pattern_times(k.S, v0, qdot);
  Vec<Coin::ni> u_off, u_on;
  unsigned status = 0;
  loops.update(q, qdot, u_off, u_on, status);
  const Vec<Coin::nv> v = loops.on->velocity();
  ASSERT_GT(ratios<Coin>(P, q, v, Vec<Coin::ni>::Zero()).maxCoeff(), 0.3);  // c = 0 already exceeds
  EXPECT_NE(status & pcdgen::control_traction_infeasible, 0u);
  const double c = loops.on->traction_scale();
  ASSERT_GE(c, 0.0);
  ASSERT_LE(c, 1.0);
  double least = INFINITY;
  for (int i = 0; i <= 10000; ++i)
    least = std::min(least, ratios<Coin>(P, q, v, Vec<Coin::ni>(i * 1e-4 * u_off)).maxCoeff());
  EXPECT_LE(ratios<Coin>(P, q, v, u_on).maxCoeff(), least * (1 + 1e-6));
}

TEST(TractionLimit, IdealFormationWithTheOptionStaysWithinTraction) {
  for (const auto controller : {pcdgen::Controller::pbvc, pcdgen::Controller::pbsc}) {
    pcdgen::SimulatorCommand c = pcdgen::default_simulator_command<Formation>();
    c.settings.controller = controller;
    c.settings.t_final = 8;
    c.settings.traction_margin = 0.95;
    const Formation::Params P;
    Formation::Gains G;
    Formation::controller_gains(G, pcdgen::gain_set(controller));
    pcdgen::State<Formation> x;
    Vec<Formation::n> dq;
    Formation::initial_state(P, G, x.q, dq);
    x.v.setZero();
    const pcdgen::SimulationSummary s =
        pcdgen::simulate<Formation>(P, G, x, c.settings, pcdgen::CsvLogger<Formation>(nullptr));
    EXPECT_EQ(s.status, pcdgen::status_ok);
    ASSERT_TRUE(s.traction.present);
    EXPECT_EQ(s.traction.exceeded, 0) << "peak " << s.traction.peak_ratio << " at " << s.traction.peak_time;
    EXPECT_LE(s.traction.peak_ratio, 0.95 * (1 + 1e-9));
    EXPECT_EQ(s.traction_limit.margin, 0.95);
    EXPECT_EQ(s.traction_limit.samples, s.samples);
    EXPECT_GT(s.traction_limit.scaled, 0);  // it did scale: the raw run exceeds μN
    EXPECT_LT(s.traction_limit.least_scale, 1.0);
    // Off: no scaling reported, and the run beyond traction as before.
    c.settings.traction_margin = 0;
    const pcdgen::SimulationSummary raw =
        pcdgen::simulate<Formation>(P, G, x, c.settings, pcdgen::CsvLogger<Formation>(nullptr));
    EXPECT_EQ(raw.traction_limit.margin, 0.0);
    EXPECT_EQ(raw.traction_limit.samples, 0);
    EXPECT_GT(raw.traction.exceeded, 0);
  }
}

// Per sample: ϕs, κs, V_s and σ, for the stop-set test below.
struct StopSetLog {
  struct Sample {
    double t, phi, kappa, V;
    int sigma;
  };
  std::unique_ptr<std::vector<Sample>> samples = std::make_unique<std::vector<Sample>>();
  void header() const {}
  void row(const pcdgen::SampleRow<Formation>& r) const {
    samples->push_back({r.t, r.m.phi_s, r.m.kappa_s, r.m.V_s, r.sigma});
  }
};

// PBVC's stop rule (Sec. IV-A) turns r to r_d once κs ≤ ε1 and ϕs ≤ ε2; with us applied, eq. (21)
// bounds ϕs(t) ≤ V_s(t̄) = ϕs(t̄) + κs(t̄) for all t after the stop t̄, whatever r does. The
// formation turns its robots by up to 0.76 rad after its stop, with commands the traction limit
// scales; scaling the s-loop's decoupling Qsr ṙ with them had lifted ϕs 70-fold above its level.
// Held here, with and without the option: V_s within 10 % of V_s(t̄) (the exact plant's zero-order
// hold and the samples where the s-loop alone exceeds traction leave it not exactly monotone),
// and ϕs within V_s(t̄), at every sample after the stop.
TEST(TractionLimit, FormationPbvcStaysInItsStopSetAfterTheStop) {
  for (const double margin : {0.95, 0.0}) {
    pcdgen::SimulatorCommand c = pcdgen::default_simulator_command<Formation>();
    c.settings.controller = pcdgen::Controller::pbvc;
    c.settings.t_final = 14;  // stops near 10 s
    c.settings.traction_margin = margin;
    const Formation::Params P;
    Formation::Gains G;
    Formation::controller_gains(G, pcdgen::gain_set(c.settings.controller));
    pcdgen::State<Formation> x;
    Vec<Formation::n> dq;
    Formation::initial_state(P, G, x.q, dq);
    x.v.setZero();
    const StopSetLog log;
    const pcdgen::SimulationSummary s = pcdgen::simulate<Formation>(P, G, x, c.settings, log);
    ASSERT_EQ(s.status, pcdgen::status_ok);
    ASSERT_TRUE(s.converged) << "margin " << margin;
    const auto& rows = *log.samples;
    const auto stop = std::find_if(rows.begin(), rows.end(), [](const auto& r) { return r.sigma == 0; });
    ASSERT_NE(stop, rows.end());
    ASSERT_LT(stop->t, 12.0) << "margin " << margin;  // at least 2 s after the stop are checked
    EXPECT_LE(stop->phi, G.pbvc_stop.phi);
    EXPECT_LE(stop->kappa, G.pbvc_stop.kappa);
    const double V_stop = stop->phi + stop->kappa;
    double V_max = 0, phi_max = 0;
    for (auto r = stop; r != rows.end(); ++r) V_max = std::max(V_max, r->V), phi_max = std::max(phi_max, r->phi);
    EXPECT_LE(V_max, 1.1 * V_stop) << "margin " << margin;
    EXPECT_LE(phi_max, V_stop) << "margin " << margin << ", stop level " << G.pbvc_stop.phi;
    EXPECT_LE(rows.back().phi, G.pbvc_stop.phi) << "margin " << margin;
  }
}

template <class Model>
std::string parse(std::vector<const char*> args, pcdgen::SimulatorCommand& c) {
  args.insert(args.begin(), "simulate");
  c = pcdgen::default_simulator_command<Model>();
  return pcdgen::parse_simulator_command_for<Model>(static_cast<int>(args.size()), args.data(), c);
}

TEST(TractionLimit, SimulatorOption) {
  pcdgen::SimulatorCommand c;
  // The WMR's spec has a traction block without traction.command_margin: off unless asked for.
  EXPECT_EQ(parse<Wmr>({}, c), "");
  EXPECT_EQ(c.settings.traction_margin, 0.0);
  EXPECT_EQ(parse<Wmr>({"--traction-limit"}, c), "");
  EXPECT_EQ(c.settings.traction_margin, 0.95);
  EXPECT_EQ(parse<Wmr>({"--traction-limit=0.5"}, c), "");
  EXPECT_EQ(c.settings.traction_margin, 0.5);
  EXPECT_EQ(parse<Wmr>({"--traction-limit=1"}, c), "");
  EXPECT_EQ(c.settings.traction_margin, 1.0);
  EXPECT_NE(parse<Wmr>({"--traction-limit=0"}, c).find("--traction-limit needs a finite number > 0 and ≤ 1"),
            std::string::npos);
  EXPECT_NE(parse<Wmr>({"--traction-limit=1.5"}, c).find("got '1.5'"), std::string::npos);
  EXPECT_NE(parse<Wmr>({"--traction-limit=nan"}, c).find("needs a finite number"), std::string::npos);
  EXPECT_NE(parse<Wmr>({"--traction-limit=x"}, c).find("needs a number after '='"), std::string::npos);
  EXPECT_NE(parse<Wmr>({"--t-final=3"}, c).find("unknown option"), std::string::npos);
  EXPECT_NE(parse<pcdgen_sys_hopping_robot::Model>({"--traction-limit"}, c).find("needs the spec's traction block"),
            std::string::npos);
  // The coin's and the formation's specs set traction.command_margin (0.95): their default, which
  // the options override.
  EXPECT_EQ(parse<Formation>({}, c), "");
  EXPECT_EQ(c.settings.traction_margin, 0.95);
  EXPECT_EQ(parse<Coin>({}, c), "");
  EXPECT_EQ(c.settings.traction_margin, 0.95);
  EXPECT_EQ(parse<Coin>({"--no-traction-limit"}, c), "");
  EXPECT_EQ(c.settings.traction_margin, 0.0);
  EXPECT_EQ(parse<Coin>({"--traction-limit=0.5"}, c), "");
  EXPECT_EQ(c.settings.traction_margin, 0.5);
  EXPECT_NE(parse<Coin>({"--no-traction-limit=0.5"}, c).find("unknown option"), std::string::npos);
}

// A ControlLoop configured with the defaults limits the coin's commands as its spec's
// traction.command_margin (0.95) says, and one with the margin set to 0 does not: over generic
// fast states, the default's command is the raw one wherever that is within 0.95 μN, and within
// 0.95 μN (ratios from the full dynamics here) wherever the state's own need allows it.
TEST(TractionLimit, SpecsCommandMarginIsTheLoopsDefault) {
  const Coin::Params P;
  const auto by_default = std::make_unique<pcdgen::ControlLoop<Coin>>();
  const auto off = std::make_unique<pcdgen::ControlLoop<Coin>>();
  typename pcdgen::ControlLoop<Coin>::Config c;
  c.controller = pcdgen::Controller::pbsc;
  by_default->configure(c);
  c.traction_margin = 0;
  off->configure(c);
  int beyond = 0;
  for (int seed = 0; seed < 24; ++seed) {
    Vec<Coin::n> q;
    for (int i = 0; i < Coin::n; ++i) q(i) = 3 * std::sin(1.0 + i + seed);
    Vec<Coin::nv> v;
    for (int i = 0; i < Coin::nv; ++i) v(i) = 2.6 * std::cos(2.0 + 3 * i + seed);
    Vec<Coin::n> qdot;
    {
      const auto w = std::make_unique<pcdgen::Workspace<Coin>>();
      pcdgen::evaluate_terms<Coin>(P, q, v, *w);
      qdot = w->dq;  // on D(q): q̇ = S v
    }
    Vec<Coin::ni> u_default, u_off;
    ASSERT_EQ(by_default->activate(0, q, qdot), pcdgen::control_ok);
    ASSERT_EQ(off->activate(0, q, qdot), pcdgen::control_ok);
    const unsigned status = by_default->update(0, q, qdot, u_default);
    off->update(0, q, qdot, u_off);
    const double raw = ratios<Coin>(P, q, v, u_off).maxCoeff();
    const double own_need = ratios<Coin>(P, q, v, Vec<Coin::ni>::Zero()).maxCoeff();
    if (raw <= 0.95) {
      EXPECT_EQ(u_default, u_off) << "seed " << seed;
    } else if (own_need <= 0.95) {
      ++beyond;
      EXPECT_NE(status & pcdgen::control_traction_scaled, 0u) << "seed " << seed;
      EXPECT_LE(ratios<Coin>(P, q, v, u_default).maxCoeff(), 0.95 * (1 + 1e-9)) << "seed " << seed;
    }
  }
  EXPECT_GT(beyond, 0);  // the states do test the limit
}

}  // namespace
