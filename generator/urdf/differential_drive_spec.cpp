#include <fmt/format.h>

#include "spec/diagnostic.hpp"
#include "urdf/urdf_import.hpp"

namespace pcdgen {

namespace {

// 12 significant digits: a URDF's decimals come back as written (0.1, not 0.09999999999999999
// from the sums of the centre of mass), far below any robot's tolerance.
std::string number(double x) { return fmt::format("{:.12g}", x); }

// A positive torque on a wheel joint drives forward when its axis is +y; the sign takes the other.
std::string signed_input(int sign, const std::string& input) { return sign > 0 ? input : "(-" + input + ")"; }

}  // namespace

std::string differential_drive_spec(const DifferentialDrive& robot, const std::string& system,
                                    const std::string& source, const UrdfImportOptions& options) {
  const std::string right = signed_input(robot.wheel_sign_right, "u_right");
  const std::string left = signed_input(robot.wheel_sign_left, "u_left");
  std::string casters;
  for (const std::string& caster : options.casters) casters += (casters.empty() ? "" : ", ") + caster;
  // Names here are identifiers (checked when read) and the path is escaped: nothing from the URDF
  // can end a YAML comment or start a key.
  return fmt::format(
      R"(# Imported by `pcdgen import-urdf` from {source} (wheels: left {left_joint}, right {right_joint}{casters}):
# a differential-drive wheeled mobile robot (Lee & Lui 2017, Fig. 8, eqs. 34-35). (x, y) is the
# centre between the wheels, the centre of mass lies a distance d ahead of it along the heading.
# From the URDF: m and Ic summed over the {links} links with mass (parallel axes to the centre of
# mass), d from the centre of mass and the wheel joints' origins, c from the wheel joints'
# origins, rw from the wheels' collision cylinders. Not in the model: the wheels' spin inertia
# about their axles ({spin} kg m^2 together) and any caster's swivel.
system: {system}
description: Differential-drive wheeled mobile robot imported from URDF (Lee & Lui 2017, Fig. 8).
parameters:
  m:  {{value: {m}, unit: kg, description: total mass}}
  Ic: {{value: {Ic}, unit: kg m^2, description: moment of inertia about the centre of mass}}
  d:  {{value: {d}, unit: m, description: distance from the wheel-axle centre to the centre of mass}}
  c:  {{value: {c}, unit: m, description: half the distance between the wheels}}
  rw: {{value: {rw}, unit: m, description: wheel radius}}
coordinates:
  s: [x, y]
  r: [theta]
# eq. (34): M = [[m, 0, -m d sinθ], [0, m, m d cosθ], [-m d sinθ, m d cosθ, Ic + m d²]]
kinetic_energy: m/2*(dx^2 + dy^2) + m*d*dtheta*(cos(theta)*dy - sin(theta)*dx) + (Ic + m*d^2)/2*dtheta^2
constraints:
  - sin(theta)*dx - cos(theta)*dy      # no side slip
actuation:
  inputs: [u_right, u_left]           # torques on the joints {right_joint} and {left_joint}
  tau:
    x: cos(theta)*({right} + {left})/rw
    y: sin(theta)*({right} + {left})/rw
    theta: c*({right} - {left})/rw
# PLACEHOLDER GOAL: written so that the spec is analysable; replace the target, the potential and
# the gains with your robot's (docs/spec-format.md, control).
control:
  target: {{x: 0, y: 0, theta: 0}}
  potential: ks/2*(x^2 + y^2)
  gains: {{ks: 10, bs: 4, kp: 20, kd: 8, w: 1.5}}
  pbvc:
    profile: {{theta: w*t}}
    stop: {{kappa: 1e-3, phi: 0.01}}
simulation: {{q0: {{x: 1, y: 1, theta: 0}}, dq0: zero, t_final: 20, dt: 1e-3}}
)",
      fmt::arg("source", escape_control(elide_middle(source, 200))), fmt::arg("left_joint", options.left_wheel),
      fmt::arg("right_joint", options.right_wheel),
      fmt::arg("casters", casters.empty() ? std::string() : "; casters " + casters),
      fmt::arg("links", robot.links_with_mass), fmt::arg("spin", number(robot.wheel_spin_inertia)),
      fmt::arg("system", system), fmt::arg("m", number(robot.m)), fmt::arg("Ic", number(robot.Ic)),
      fmt::arg("d", number(robot.d)), fmt::arg("c", number(robot.c)), fmt::arg("rw", number(robot.rw)),
      fmt::arg("right", right), fmt::arg("left", left));
}

}  // namespace pcdgen
