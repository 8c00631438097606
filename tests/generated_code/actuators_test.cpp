// The runtime's actuator model (runtime/pcdgen/actuators.hpp) on its own: the torque–speed
// envelope, the first-order lag, the transport delay, and the realism u_max as an extra limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <pcdgen/actuators.hpp>

namespace {

using pcdgen::Actuator;
using pcdgen::ActuatorBank;
using pcdgen::torque_range;

// A geared motor: G = 51, τs = 0.05 N m (G·τs = 2.55 N m at the joint), ω0 = 700 rad/s (joint
// no-load speed ω0/G ≈ 13.7 rad/s), torque limit 1.5 N m.
Actuator geared() {
  Actuator a;
  a.torque_limit = 1.5;
  a.gear_ratio = 51;
  a.stall_torque = 0.05;
  a.no_load_speed = 700;
  return a;
}

TEST(actuators, IdealActuatorIsUnlimited) {
  const pcdgen::TorqueRange r = torque_range(Actuator{}, 123.0);
  EXPECT_EQ(r.hi, pcdgen::unlimited);
  EXPECT_EQ(r.lo, -pcdgen::unlimited);
}

TEST(actuators, AtRestTheLimitIsTheSmallerOfTorqueLimitAndGearedStallTorque) {
  Actuator a = geared();
  pcdgen::TorqueRange r = torque_range(a, 0.0);
  EXPECT_DOUBLE_EQ(r.hi, 1.5);  // min(1.5, 51·0.05 = 2.55)
  EXPECT_DOUBLE_EQ(r.lo, -1.5);
  a.torque_limit = 10;
  r = torque_range(a, 0.0);
  EXPECT_DOUBLE_EQ(r.hi, 51 * 0.05);
  EXPECT_DOUBLE_EQ(r.lo, -51 * 0.05);
}

TEST(actuators, AtMotorNoLoadSpeedTheDrivingTorqueIsZero) {
  const Actuator a = geared();
  const double omega0_joint = 700.0 / 51.0;
  pcdgen::TorqueRange r = torque_range(a, omega0_joint);
  EXPECT_NEAR(r.hi, 0.0, 1e-12);  // no torque in the direction of motion
  EXPECT_DOUBLE_EQ(r.lo, -1.5);   // braking: up to G·τs, clipped by the torque limit
  r = torque_range(a, -omega0_joint);
  EXPECT_NEAR(r.lo, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.hi, 1.5);
  // Beyond the no-load speed the driving torque stays 0 (never negative).
  r = torque_range(a, 2 * omega0_joint);
  EXPECT_EQ(r.hi, 0.0);
}

TEST(actuators, TheDrivingTorqueFallsLinearlyWithMotorSpeed) {
  Actuator a = geared();
  a.torque_limit = pcdgen::unlimited;
  const double omega = 0.25 * 700.0 / 51.0;  // a quarter of the no-load speed
  EXPECT_NEAR(torque_range(a, omega).hi, 0.75 * 51 * 0.05, 1e-12);
  EXPECT_NEAR(pcdgen::motor_speed(a, -omega), 175.0, 1e-12);
}

// The DC-motor model with a Pololu 37D-like motor: G = 18.75, τs = 0.049 N m, ω0 = 1047 rad/s,
// Is = 5.5 A. With the driver's limit I, the motor torque is capped at τs·I/Is. Each bound below
// is G·τs·(±1 − G·ω/ω0), clipped to that cap, written out by hand.
Actuator dc_motor(double current_limit) {
  Actuator a;
  a.gear_ratio = 18.75;
  a.stall_torque = 0.049;
  a.no_load_speed = 1047;
  a.stall_current = 5.5;
  a.current_limit = current_limit;
  return a;
}
constexpr double dc_peak = 18.75 * 0.049;          // G·τs = 0.91875 N m at the joint
constexpr double dc_joint_no_load = 1047 / 18.75;  // 55.84 rad/s at the joint

TEST(actuators, DcMotorAtRestIsTheStallTorqueWithinTheCurrentLimit) {
  pcdgen::TorqueRange r = torque_range(dc_motor(5.5), 0.0);
  EXPECT_DOUBLE_EQ(r.hi, dc_peak);
  EXPECT_DOUBLE_EQ(r.lo, -dc_peak);
  r = torque_range(dc_motor(2.75), 0.0);  // half the stall current: half the stall torque
  EXPECT_DOUBLE_EQ(r.hi, dc_peak / 2);
  EXPECT_DOUBLE_EQ(r.lo, -dc_peak / 2);
}

TEST(actuators, DcMotorBrakesAboveTheNoLoadSpeedWhereTheEnvelopeCoasts) {
  const double omega = 1.2 * dc_joint_no_load;
  const pcdgen::TorqueRange r = torque_range(dc_motor(5.5), omega);
  EXPECT_NEAR(r.hi, -0.2 * dc_peak, 1e-12);  // even full voltage forward brakes
  EXPECT_DOUBLE_EQ(r.lo, -dc_peak);          // −G·τs·2.2, clipped at the current limit
  Actuator envelope = dc_motor(5.5);
  envelope.current_limit = pcdgen::unlimited;  // the present envelope
  EXPECT_EQ(torque_range(envelope, omega).hi, 0.0);
  // Far above, both ends are at the limit: the motor brakes at it whatever is commanded.
  const pcdgen::TorqueRange far = torque_range(dc_motor(5.5), 5 * dc_joint_no_load);
  EXPECT_DOUBLE_EQ(far.hi, -dc_peak);
  EXPECT_DOUBLE_EQ(far.lo, -dc_peak);
}

TEST(actuators, DcMotorGeneratesBeyondTheStallTorqueWhenBackDriven) {
  // Twice the stall current allowed; driven backwards at half the no-load speed.
  const double omega = -0.5 * dc_joint_no_load;
  const pcdgen::TorqueRange r = torque_range(dc_motor(11), omega);
  EXPECT_NEAR(r.hi, 1.5 * dc_peak, 1e-12);   // against the motion: G·τs·(1 + 0.5)
  EXPECT_NEAR(r.lo, -0.5 * dc_peak, 1e-12);  // with it: G·τs·(−1 + 0.5)
  // The envelope caps braking at G·τs.
  Actuator envelope = dc_motor(11);
  envelope.current_limit = pcdgen::unlimited;
  EXPECT_DOUBLE_EQ(torque_range(envelope, omega).hi, dc_peak);
  // A torque limit clips both ends of the DC model the same way.
  Actuator limited = dc_motor(11);
  limited.torque_limit = 1.0;
  EXPECT_DOUBLE_EQ(torque_range(limited, omega).hi, 1.0);
  const pcdgen::TorqueRange braking = torque_range(limited, 3 * dc_joint_no_load);
  EXPECT_DOUBLE_EQ(braking.hi, -1.0);
  EXPECT_LE(braking.lo, braking.hi);
}

// The DC motor written the way its datasheet reads: supply Vs, winding resistance R, torque
// constant kt and back-EMF constant ke, with R = Vs/Is, kt = τs/Is and ke = Vs/ω0 (the line
// through the stall point and the no-load point). At winding voltage V the motor torque is
// kt·(V − ke·G·ω)/R, G times that at the joint; the driver's voltage is within ±Vs and its current
// within ±I. The range's ends are the two supply rails, each clipped by the current limit.
TEST(actuators, DcMotorRangeIsTheWindingLawAtBothSupplyRails) {
  const double Vs = 12, Is = 5.5, tau_s = 0.049, omega0 = 1047, G = 18.75, I = 4.0;
  const double R = Vs / Is, kt = tau_s / Is, ke = Vs / omega0;
  const auto joint_torque = [&](double V, double omega) {
    const double current = std::clamp((V - ke * G * omega) / R, -I, I);
    return G * kt * current;
  };
  for (const double omega : {-120.0, -55.84, -20.0, -1.0, 0.0, 3.0, 27.9, 55.84, 60.0, 200.0}) {
    const pcdgen::TorqueRange r = torque_range(dc_motor(I), omega);
    EXPECT_NEAR(r.hi, joint_torque(Vs, omega), 1e-12) << "omega " << omega;
    EXPECT_NEAR(r.lo, joint_torque(-Vs, omega), 1e-12) << "omega " << omega;
    EXPECT_LE(r.lo, r.hi);
  }
}

TEST(actuators, DcMotorGivesZeroTorqueAtTheNoLoadSpeedAndBrakesAtTheCurrentLimitAbove) {
  // At the no-load speed full forward voltage balances the back-EMF: no current, no torque.
  pcdgen::TorqueRange r = torque_range(dc_motor(5.5), dc_joint_no_load);
  EXPECT_NEAR(r.hi, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.lo, -dc_peak);  // −2 G·τs, clipped at the stall current
  // Just above it the forward end is a small braking torque, proportional to the excess speed.
  r = torque_range(dc_motor(5.5), 1.01 * dc_joint_no_load);
  EXPECT_LT(r.hi, 0.0);
  EXPECT_NEAR(r.hi, -0.01 * dc_peak, 1e-12);
  // A driver limited to 2 A caps every torque at G·τs·2/5.5, driving and braking alike.
  r = torque_range(dc_motor(2.0), 0.5 * dc_joint_no_load);
  EXPECT_NEAR(r.hi, dc_peak * 2 / 5.5, 1e-12);  // the line gives 0.5 G·τs, above the cap
  EXPECT_NEAR(r.lo, -dc_peak * 2 / 5.5, 1e-12);
  r = torque_range(dc_motor(2.0), 0.9 * dc_joint_no_load);
  EXPECT_NEAR(r.hi, 0.1 * dc_peak, 1e-12);  // the line, now below the cap
}

// The gearbox's efficiency η scales the torque at the joint, not the speed: the stall torque
// η·G·τs, the line η·G·τs·(1 − G|ω|/ω0) (the same no-load speed), and the DC model's current cap.
TEST(actuators, GearEfficiencyScalesTheStallTorqueAtTheWheel) {
  Actuator a = geared();
  a.torque_limit = pcdgen::unlimited;
  a.gear_efficiency = 0.9;
  const double omega = 0.25 * 700 / 51;  // a quarter of the joint's no-load speed
  EXPECT_DOUBLE_EQ(torque_range(a, 0.0).hi, 0.9 * 51 * 0.05);
  EXPECT_DOUBLE_EQ(torque_range(a, 0.0).lo, -0.9 * 51 * 0.05);
  EXPECT_DOUBLE_EQ(torque_range(a, omega).hi, 0.9 * 51 * 0.05 * (1 - 0.25));
  EXPECT_DOUBLE_EQ(torque_range(a, 700.0 / 51).hi, 0.0);  // the no-load speed is the motor's
  a.stall_current = 2;
  a.current_limit = 1;  // half the stall current: the cap is η·G·τs/2
  EXPECT_DOUBLE_EQ(torque_range(a, 0.0).hi, 0.9 * 51 * 0.05 / 2);
  EXPECT_DOUBLE_EQ(torque_range(a, 3 * 700.0 / 51).lo, -0.9 * 51 * 0.05 / 2);  // braking at the cap
  a.current_limit = 2;
  EXPECT_DOUBLE_EQ(torque_range(a, omega).hi, 0.9 * 51 * 0.05 * (1 - 0.25));
  // torque_limit is the joint's own and is not scaled.
  a.torque_limit = 1.0;
  EXPECT_DOUBLE_EQ(torque_range(a, 0.0).hi, 1.0);
}

TEST(actuators, ExtraLimitIsOneMoreTorqueLimit) {
  const pcdgen::TorqueRange r = torque_range(geared(), 0.0, 0.4);
  EXPECT_DOUBLE_EQ(r.hi, 0.4);
  EXPECT_DOUBLE_EQ(r.lo, -0.4);
}

TEST(actuators, LagReaches63PercentAfterOneTimeConstant) {
  Actuator a;
  a.lag = 0.05;
  ActuatorBank<1> bank({a}, pcdgen::unlimited);
  pcdgen::Vec<1> u_cmd, u, omega = pcdgen::Vec<1>::Zero();
  std::array<bool, 1> limited{};
  u_cmd << 2.0;
  // One control sample of 5 ms in 20 integration steps, ten samples: 50 ms = one time constant.
  for (int k = 0; k < 10; ++k) {
    bank.command(u_cmd);
    for (int j = 0; j < 20; ++j) bank.advance(0.005 / 20);
  }
  bank.apply(omega, u, limited);
  EXPECT_NEAR(u(0), 2.0 * (1 - std::exp(-1.0)), 1e-12);
  EXPECT_NEAR(u(0) / 2.0, 0.632, 1e-3);
  EXPECT_FALSE(limited[0]);
}

TEST(actuators, DelayOfKSamplesShiftsTheAppliedInputByExactlyKSamples) {
  for (int delay : {0, 1, 3, pcdgen::max_actuator_delay}) {
    Actuator a;
    a.delay = delay;
    ActuatorBank<2> bank({a, Actuator{}}, pcdgen::unlimited);
    pcdgen::Vec<2> u_cmd, u, omega = pcdgen::Vec<2>::Zero();
    std::array<bool, 2> limited{};
    for (int k = 0; k < 200; ++k) {
      const double c = std::sin(0.1 * k) + 0.01 * k;
      u_cmd << c, -c;
      bank.command(u_cmd);
      bank.apply(omega, u, limited);
      const double expected = k >= delay ? std::sin(0.1 * (k - delay)) + 0.01 * (k - delay) : 0.0;
      ASSERT_EQ(u(0), expected) << "delay " << delay << ", sample " << k;
      ASSERT_EQ(u(1), -c) << "the other input has no delay";
    }
  }
}

TEST(actuators, AppliedInputIsClippedAndReportedAsLimited) {
  ActuatorBank<1> bank({geared()}, pcdgen::unlimited);
  pcdgen::Vec<1> u_cmd, u, omega;
  std::array<bool, 1> limited{};
  u_cmd << 5.0;
  omega << 0.5 * 700.0 / 51.0;  // half the no-load speed: 1.275 N m forward
  bank.command(u_cmd);
  bank.apply(omega, u, limited);
  EXPECT_NEAR(u(0), 0.5 * 51 * 0.05, 1e-12);
  EXPECT_TRUE(limited[0]);
  u_cmd << -0.2;  // braking, well inside
  bank.command(u_cmd);
  bank.apply(omega, u, limited);
  EXPECT_EQ(u(0), -0.2);
  EXPECT_FALSE(limited[0]);
}

}  // namespace
