#include <console_bridge/console.h>
#include <fmt/format.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

#include "io/text.hpp"
#include "spec/diagnostic.hpp"
#include "spec/limits.hpp"
#include "spec/spec_reader.hpp"
#include "urdf/urdf_import.hpp"

namespace pcdgen {

namespace {

using Matrix3 = std::array<std::array<double, 3>, 3>;
using Vector = std::array<double, 3>;

// A link's or a joint's frame in the root link's frame, at zero joint positions.
struct Frame {
  Matrix3 R{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  Vector p{0, 0, 0};
};

Matrix3 rotation_of(const urdf::Rotation& q) {
  const double x = q.x, y = q.y, z = q.z, w = q.w;
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
           {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
           {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}}};
}

Vector times(const Matrix3& R, const Vector& v) {
  Vector out{0, 0, 0};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[i] += R[i][j] * v[j];
  return out;
}

Matrix3 times(const Matrix3& A, const Matrix3& B) {
  Matrix3 out{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) out[i][j] += A[i][k] * B[k][j];
  return out;
}

Frame compose(const Frame& parent, const urdf::Pose& pose) {
  Frame f;
  f.R = times(parent.R, rotation_of(pose.rotation));
  const Vector local = times(parent.R, Vector{pose.position.x, pose.position.y, pose.position.z});
  for (int i = 0; i < 3; ++i) f.p[i] = parent.p[i] + local[i];
  return f;
}

// urdfdom reports through console_bridge: its messages become the error's reason.
class CollectMessages : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && messages.size() < 4) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

class UseHandler {
 public:
  explicit UseHandler(console_bridge::OutputHandler* handler) : previous_(console_bridge::getOutputHandler()) {
    console_bridge::useOutputHandler(handler);
  }
  ~UseHandler() { console_bridge::useOutputHandler(previous_); }
  UseHandler(const UseHandler&) = delete;
  UseHandler& operator=(const UseHandler&) = delete;

 private:
  console_bridge::OutputHandler* previous_;
};

struct Locations {
  SourceLocation robot;
  std::map<std::string, SourceLocation> joints, links;
};

// TinyXML (the parser under urdfdom) for what urdfdom does not give: where an element is, and
// where malformed XML goes wrong.
Locations locate(const std::string& path, const std::string& text) {
  TiXmlDocument document;
  document.Parse(text.c_str());
  if (document.Error()) {
    SourceLocation where{path, document.ErrorRow(), document.ErrorCol()};
    std::string reason = std::string("malformed XML: ") + escape_control(document.ErrorDesc());
    if (where.line <= 0 && text.find("</robot>") == std::string::npos) {
      // TinyXML gives no position for some errors at the end of the input: a file cut short.
      where.line = 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
      where.column =
          static_cast<int>(text.size() - (text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1)) + 1;
      reason += " (the file ends before </robot>)";
    }
    if (where.line <= 0) where.column = 0;
    throw SpecError(where, reason);
  }
  const TiXmlElement* robot = document.RootElement();
  if (!robot || std::string(robot->Value()) != "robot")
    throw SpecError({path, robot ? robot->Row() : 0, robot ? robot->Column() : 0},
                    "not a URDF: the root element must be <robot>");
  Locations where;
  where.robot = {path, robot->Row(), robot->Column()};
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (!name) continue;
    const std::string kind = e->Value();
    if (kind == "joint") where.joints.emplace(name, SourceLocation{path, e->Row(), e->Column()});
    if (kind == "link") where.links.emplace(name, SourceLocation{path, e->Row(), e->Column()});
  }
  return where;
}

std::string type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "of unknown type";
  }
}

SourceLocation at(const std::map<std::string, SourceLocation>& where, const std::string& name,
                  const SourceLocation& fallback) {
  const auto it = where.find(name);
  return it == where.end() ? fallback : it->second;
}

bool finite(const Vector& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

}  // namespace

std::string read_urdf_file(const std::string& path) { return read_bounded_file(path, "URDF"); }

DifferentialDrive read_differential_drive(const std::string& path, const std::string& text,
                                          const UrdfImportOptions& options) {
  const SourceLocation file{path, 0, 0};
  if (text.find('\0') != std::string::npos) throw SpecError(file, "not a URDF: the file contains NUL bytes");
  const bool xacro_name = path.size() >= 6 && path.compare(path.size() - 6, 6, ".xacro") == 0;
  if (xacro_name || text.find("xmlns:xacro") != std::string::npos)
    throw SpecError(file,
                    "a xacro file: expand it to plain URDF first (`xacro robot.urdf.xacro > robot.urdf`, from ROS; "
                    "xacro is not packaged in Debian 12), then import the .urdf");
  const Locations where = locate(path, text);

  CollectMessages messages;
  urdf::ModelInterfaceSharedPtr model;
  {
    const UseHandler quiet(&messages);
    try {
      model = urdf::parseURDF(text);
    } catch (const std::exception& e) {
      messages.messages.emplace_back(e.what());
    }
  }
  if (!model)
    throw SpecError(where.robot,
                    "not a valid URDF: " + (messages.messages.empty()
                                                ? std::string("urdfdom refused it")
                                                : escape_control(elide_middle(joined(messages.messages, "; ")))));

  // The joints named on the command line: present, of a type that turns, named as the spec's names are.
  std::set<std::string> movable;
  auto joint = [&](const std::string& name, const std::string& role) {
    const urdf::JointConstSharedPtr j = model->getJoint(name);
    if (!j) {
      std::vector<std::string> names;
      for (const auto& [n, location] : where.joints) names.push_back(escape_control(elide_middle(n, 60)));
      throw SpecError(where.robot, fmt::format("no joint '{}' (the {}) in the URDF; its joints: {}",
                                               escape_control(elide_middle(name, 60)), role,
                                               names.empty() ? std::string("none") : joined(names)));
    }
    const SourceLocation location = at(where.joints, name, where.robot);
    if (const std::string problem = name_problem(name); !problem.empty())
      throw SpecError(location,
                      fmt::format("joint '{}' (the {}): {}", escape_control(elide_middle(name, 60)), role, problem));
    if (j->type != urdf::Joint::CONTINUOUS && j->type != urdf::Joint::REVOLUTE)
      throw SpecError(location,
                      fmt::format("joint '{}' (the {}) is {}: a wheel or a swivel caster turns about its axis "
                                  "(continuous or revolute)",
                                  name, role, type_name(j->type)));
    if (!movable.insert(name).second) throw SpecError(location, fmt::format("joint '{}' is named twice", name));
    return j;
  };
  const urdf::JointConstSharedPtr left = joint(options.left_wheel, "left wheel");
  const urdf::JointConstSharedPtr right = joint(options.right_wheel, "right wheel");
  for (const std::string& caster : options.casters) joint(caster, "caster");
  for (const auto& [name, j] : model->joints_)
    if (j->type != urdf::Joint::FIXED && !movable.count(name))
      throw SpecError(at(where.joints, name, where.robot),
                      fmt::format("joint '{}' is {} and moves: a differential-drive robot's other joints must be fixed "
                                  "(name a swivel caster with --caster)",
                                  escape_control(elide_middle(name, 60)), type_name(j->type)));

  // Frames of every link in the root link's frame (the chassis), at zero joint positions.
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw SpecError(where.robot, "the URDF has no root link");
  std::map<std::string, Frame> frames{{root->name, Frame{}}};
  std::map<std::string, Frame> joint_frames;
  std::map<std::string, bool> rigid{{root->name, true}};  // attached to the chassis through fixed joints only
  std::vector<urdf::LinkConstSharedPtr> pending{root};
  while (!pending.empty()) {
    const urdf::LinkConstSharedPtr link = pending.back();
    pending.pop_back();
    for (const urdf::JointSharedPtr& j : link->child_joints) {
      const Frame f = compose(frames.at(link->name), j->parent_to_joint_origin_transform);
      if (!finite(f.p)) throw SpecError(at(where.joints, j->name, where.robot), "the joint's origin is not finite");
      joint_frames[j->name] = f;
      frames[j->child_link_name] = f;
      rigid[j->child_link_name] = rigid.at(link->name) && j->type == urdf::Joint::FIXED;
      if (const urdf::LinkConstSharedPtr child = model->getLink(j->child_link_name)) pending.push_back(child);
    }
  }
  for (const auto& j : {left, right})
    if (!rigid.at(j->parent_link_name))
      throw SpecError(at(where.joints, j->name, where.robot),
                      fmt::format("the wheel joint '{}' hangs from '{}', which moves against the chassis '{}': the "
                                  "wheels must be attached to the chassis (through fixed joints only)",
                                  j->name, escape_control(j->parent_link_name), escape_control(root->name)));

  DifferentialDrive robot;
  robot.robot = model->getName();
  // The wheels: centres at the joints' origins, axles along the chassis' y axis.
  auto axle_sign = [&](const urdf::JointConstSharedPtr& j) {
    Vector axis = times(joint_frames.at(j->name).R, Vector{j->axis.x, j->axis.y, j->axis.z});
    const double norm = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    const double along = norm > 0 ? axis[1] / norm : 0;
    if (!(std::abs(along) > 1 - 1e-6))
      throw SpecError(at(where.joints, j->name, where.robot),
                      fmt::format("the wheel joint '{}' turns about ({:.6g}, {:.6g}, {:.6g}) in the chassis frame: a "
                                  "differential drive's wheels turn about the lateral (y) axis",
                                  j->name, axis[0], axis[1], axis[2]));
    return along > 0 ? 1 : -1;
  };
  robot.wheel_sign_left = axle_sign(left);
  robot.wheel_sign_right = axle_sign(right);
  const Vector pl = joint_frames.at(left->name).p, pr = joint_frames.at(right->name).p;
  const double tolerance = 1e-6;  // metres: URDF numbers are decimals written by hand
  if (std::abs(pl[0] - pr[0]) > tolerance || std::abs(pl[2] - pr[2]) > tolerance)
    throw SpecError(at(where.joints, right->name, where.robot),
                    fmt::format("the wheels are not side by side: left at ({:.6g}, {:.6g}, {:.6g}), right at ({:.6g}, "
                                "{:.6g}, {:.6g}) m; a differential drive's wheel centres differ only in y",
                                pl[0], pl[1], pl[2], pr[0], pr[1], pr[2]));
  if (!(pl[1] > pr[1]))
    throw SpecError(
        at(where.joints, left->name, where.robot),
        fmt::format("the left wheel '{}' lies at y = {:.6g} m, right of the right wheel '{}' (y = {:.6g} m): "
                    "swap the two names of --wheels",
                    left->name, pl[1], right->name, pr[1]));
  robot.c = (pl[1] - pr[1]) / 2;
  const Vector axle{(pl[0] + pr[0]) / 2, (pl[1] + pr[1]) / 2, (pl[2] + pr[2]) / 2};

  // The wheel radius: each wheel link's collision cylinder, its axis along the axle.
  auto radius = [&](const urdf::JointConstSharedPtr& j) {
    const urdf::LinkConstSharedPtr wheel = model->getLink(j->child_link_name);
    const SourceLocation location = at(where.links, j->child_link_name, where.robot);
    for (const urdf::CollisionSharedPtr& c : wheel->collision_array) {
      if (!c || !c->geometry || c->geometry->type != urdf::Geometry::CYLINDER) continue;
      const Frame f = compose(frames.at(wheel->name), c->origin);
      const Vector axis = times(f.R, Vector{0, 0, 1});
      if (!(std::abs(axis[1]) > 1 - 1e-6))
        throw SpecError(location, fmt::format("the collision cylinder of wheel link '{}' lies along ({:.6g}, {:.6g}, "
                                              "{:.6g}), not along the axle (y)",
                                              escape_control(wheel->name), axis[0], axis[1], axis[2]));
      const double r = static_cast<const urdf::Cylinder&>(*c->geometry).radius;
      if (!(std::isfinite(r) && r > 0))
        throw SpecError(location, "the wheel's collision cylinder has no positive radius");
      return r;
    }
    throw SpecError(location, fmt::format("wheel link '{}' has no collision cylinder: the wheel radius comes from it",
                                          escape_control(wheel->name)));
  };
  const double rl = radius(left), rr = radius(right);
  if (std::abs(rl - rr) > tolerance)
    throw SpecError(
        at(where.links, right->child_link_name, where.robot),
        fmt::format("the wheels' radii differ ({:.6g} and {:.6g} m): the model has one wheel radius", rl, rr));
  robot.rw = (rl + rr) / 2;

  // Mass, centre of mass and the inertia about the vertical axis, summed over every link; the
  // wheels' spin about their axles is not in the model of eq. (34) and is reported separately.
  struct Body {
    double mass;
    Vector p;
    double izz;
  };
  std::vector<Body> bodies;
  for (const auto& [name, f] : frames) {
    const urdf::LinkConstSharedPtr link = model->getLink(name);
    if (!link || !link->inertial) continue;
    const urdf::Inertial& in = *link->inertial;
    const SourceLocation location = at(where.links, name, where.robot);
    if (!(std::isfinite(in.mass) && in.mass >= 0))
      throw SpecError(location, fmt::format("link '{}' has mass {}: a mass is finite and not negative",
                                            escape_control(name), in.mass));
    const Frame c = compose(f, in.origin);
    const Matrix3 local{{{in.ixx, in.ixy, in.ixz}, {in.ixy, in.iyy, in.iyz}, {in.ixz, in.iyz, in.izz}}};
    Matrix3 Rt{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Rt[i][j] = c.R[j][i];
    const Matrix3 I = times(times(c.R, local), Rt);
    if (!(std::isfinite(I[2][2]) && I[2][2] >= 0 && std::isfinite(I[1][1]) && I[1][1] >= 0))
      throw SpecError(location,
                      fmt::format("link '{}' has an inertia that is not finite or not positive", escape_control(name)));
    if (in.mass == 0) continue;
    bodies.push_back({in.mass, c.p, I[2][2]});
    ++robot.links_with_mass;
    if (name == left->child_link_name || name == right->child_link_name) robot.wheel_spin_inertia += I[1][1];
  }
  Vector centre{0, 0, 0};
  for (const Body& b : bodies) {
    robot.m += b.mass;
    for (int i = 0; i < 3; ++i) centre[i] += b.mass * b.p[i];
  }
  if (!(robot.m > 0)) throw SpecError(where.robot, "no link has a mass (<inertial><mass>): the model needs m > 0");
  for (double& x : centre) x /= robot.m;
  if (std::abs(centre[1] - axle[1]) > tolerance)
    throw SpecError(where.robot,
                    fmt::format("the centre of mass lies {:.6g} m beside the heading axis (the line through the axle "
                                "centre along x): the model of eq. (34) has it on that axis, a distance d ahead",
                                centre[1] - axle[1]));
  robot.d = centre[0] - axle[0];
  for (const Body& b : bodies) {
    const double dx = b.p[0] - centre[0], dy = b.p[1] - centre[1];
    robot.Ic += b.izz + b.mass * (dx * dx + dy * dy);
  }
  if (!(robot.Ic > 0))
    throw SpecError(where.robot, "the inertia about the vertical axis is zero: the model needs Ic > 0");
  return robot;
}

}  // namespace pcdgen
