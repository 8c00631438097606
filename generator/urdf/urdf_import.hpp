#pragma once
// URDF in (`pcdgen import-urdf`, docs/urdf.md): a differential-drive robot's URDF becomes a spec
// of the wheeled mobile robot of the paper (Fig. 8, eqs. 34-35) whose mass, inertia and geometry
// come from the URDF: the wheel radius rw from the wheels' collision cylinders, the half axle c
// from the wheel joints' origins, the total mass m, the inertia Ic about the vertical axis through
// the centre of mass and its offset d ahead of the axle from every link's inertial. The user
// adds the goal (a commented placeholder is written so the spec is analysable). Errors point
// into the URDF (file:line:column of the element) and nothing is written on any of them.
#include <optional>
#include <string>
#include <vector>

namespace pcdgen {

struct UrdfImportOptions {
  std::string left_wheel, right_wheel;  // the wheel joints (continuous or revolute)
  std::vector<std::string> casters;     // passive joints that may move (swivel casters): mass only
  std::string system;                   // the spec's system name (default: the URDF robot's name)
};

// The differential-drive parameters, in SI units, with what they came from (for the comments).
struct DifferentialDrive {
  std::string robot;  // the URDF's robot name
  double m = 0, Ic = 0, d = 0, c = 0, rw = 0;
  int wheel_sign_left = 1, wheel_sign_right = 1;  // +1: the joint axis is +y (a positive torque drives forward)
  double wheel_spin_inertia = 0;                  // the wheels' inertia about their axles (left out of eq. 34)
  int links_with_mass = 0;
};

// The URDF's bytes, read once in bounded pieces (the spec-size limit: a URDF is no larger than a
// spec, and /dev/zero never ends). Throws SpecError.
std::string read_urdf_file(const std::string& path);

// Reads the URDF at `path` (its bytes `text`) and derives the robot's parameters. Throws SpecError
// with the URDF location.
DifferentialDrive read_differential_drive(const std::string& path, const std::string& text,
                                          const UrdfImportOptions& options);

// The spec text (YAML) of that robot, named `system`.
std::string differential_drive_spec(const DifferentialDrive& robot, const std::string& system,
                                    const std::string& source, const UrdfImportOptions& options);

}  // namespace pcdgen
