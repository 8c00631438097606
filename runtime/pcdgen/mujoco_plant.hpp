// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// A MuJoCo model (MJCF) as the plant of a generated system (docs/physics.md): each spec
// coordinate is read from one hinge or slide joint (q = scale · qpos + offset), each spec input is
// written to one actuator (ctrl = u / gear). pcdgen imposes no constraint here: MuJoCo's contacts
// and friction produce the rolling constraint, or fail to, and the slip is measured at the
// contacts. Links with -lmujoco (Debian's libmujoco-dev 2.2).
#include <mujoco/mujoco.h>

#include "pcdgen/runtime.hpp"  // first of pcdgen's: it configures Eigen

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace pcdgen {

struct MujocoJoint {
  std::string coordinate, joint;
  double scale = 1, offset = 0;
  int line = 0, column = 0;  // where the spec's plant block maps it (0: unknown)
};

struct MujocoActuator {
  std::string input, actuator;
  int line = 0, column = 0;
};

// The spec's plant block as the generated program holds it.
struct MujocoPlantSpec {
  std::string mjcf;                    // the MJCF file
  std::string spec_file;               // the spec, for located messages
  int mjcf_line = 0, mjcf_column = 0;  // where the spec writes plant.mjcf, for a run that resolves it
  std::vector<MujocoJoint> joints;
  std::vector<MujocoActuator> actuators;
  std::vector<std::string> slip_geoms;  // empty: every geom in a contact with friction
  double friction = 0;                  // > 0: the sliding friction of every geom that has friction
  double slip_threshold = 0.01;         // [m/s]
  int plant_line = 0, plant_column = 0;
};

// What the contacts do at one instant: the fastest contact point (its tangential velocity
// relative to the other geom) and the largest friction force against the friction cone, |f_t| / (μ f_n).
struct ContactState {
  double slip = 0, traction = 0;
  int contacts = 0;
};

template <class Model>
class MujocoPlant {
 public:
  static constexpr int n = Model::n, ni = Model::ni;

  MujocoPlant() = default;
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;
  ~MujocoPlant() {
    if (d_) mj_deleteData(d_);
    if (m_) mj_deleteModel(m_);
  }

  // Loads the MJCF and resolves the mapping; "" or the error, located in the spec where it can be.
  std::string load(const MujocoPlantSpec& s) {
    spec_ = s;
    // MuJoCo's default handlers also append to MUJOCO_LOG.TXT in the working directory: a run
    // writes nothing but its outputs, so its messages go to standard error only.
    mju_user_warning = [](const char* message) { std::fprintf(stderr, "MuJoCo: warning: %s\n", message); };
    mju_user_error = [](const char* message) { std::fprintf(stderr, "MuJoCo: error: %s\n", message); };
    char error[1000] = "";
    m_ = mj_loadXML(s.mjcf.c_str(), nullptr, error, sizeof error);
    if (!m_) return where(s.plant_line, s.plant_column) + "MuJoCo cannot load " + s.mjcf + ": " + error;
    d_ = mj_makeData(m_);
    if (!d_) return where(s.plant_line, s.plant_column) + "MuJoCo cannot allocate the data of " + s.mjcf;
    std::array<bool, n> mapped{};
    for (const MujocoJoint& j : s.joints) {
      const int i = index_of(Model::coordinate_names, j.coordinate);
      if (i < 0) return where(j.line, j.column) + "the generated model has no coordinate '" + j.coordinate + "'";
      const int id = mj_name2id(m_, mjOBJ_JOINT, j.joint.c_str());
      if (id < 0) return where(j.line, j.column) + "no joint '" + j.joint + "' in " + s.mjcf;
      if (m_->jnt_type[id] != mjJNT_HINGE && m_->jnt_type[id] != mjJNT_SLIDE)
        return where(j.line, j.column) + "joint '" + j.joint + "' is not a hinge or slide joint (one coordinate each)";
      mapped[i] = true;
      qadr_[i] = m_->jnt_qposadr[id];
      vadr_[i] = m_->jnt_dofadr[id];
      scale_[i] = j.scale;
      offset_[i] = j.offset;
    }
    for (int i = 0; i < n; ++i)
      if (!mapped[i])
        return where(s.plant_line, s.plant_column) + "coordinate '" + Model::coordinate_names[i] +
               "' has no joint in plant.joints";
    std::array<bool, ni> driven{};
    for (const MujocoActuator& a : s.actuators) {
      const int i = index_of(Model::input_names, a.input);
      if (i < 0) return where(a.line, a.column) + "the generated model has no input '" + a.input + "'";
      const int id = mj_name2id(m_, mjOBJ_ACTUATOR, a.actuator.c_str());
      if (id < 0) return where(a.line, a.column) + "no actuator '" + a.actuator + "' in " + s.mjcf;
      if (!(m_->actuator_gear[6 * id] != 0))
        return where(a.line, a.column) + "actuator '" + a.actuator + "' has gear 0";
      // command() solves MuJoCo's force = gain·ctrl + b0 + b1·length + b2·velocity for ctrl: a
      // fixed gain, no activation dynamics, and for a length or velocity bias (a DC motor's
      // back-EMF) a joint transmission, whose length and velocity are gear·qpos and gear·qvel.
      const mjtNum* bias = m_->actuator_biasprm + mjNBIAS * id;
      const bool affine = m_->actuator_biastype[id] == mjBIAS_AFFINE;
      if (m_->actuator_dyntype[id] != mjDYN_NONE || m_->actuator_gaintype[id] != mjGAIN_FIXED ||
          !(m_->actuator_gainprm[mjNGAIN * id] != 0) || (m_->actuator_biastype[id] != mjBIAS_NONE && !affine) ||
          (affine && (bias[1] != 0 || bias[2] != 0) &&
           (m_->actuator_trntype[id] != mjTRN_JOINT || m_->jnt_type[m_->actuator_trnid[2 * id]] != mjJNT_HINGE)))
        return where(a.line, a.column) + "actuator '" + a.actuator +
               "' is neither a motor nor a fixed-gain affine actuator on a hinge (a DC motor's line)";
      driven[i] = true;
      actuator_[i] = id;
      gear_[i] = m_->actuator_gear[6 * id];
      gain_[i] = m_->actuator_gainprm[mjNGAIN * id];
      bias_[i] = affine ? std::array<double, 3>{bias[0], bias[1], bias[2]} : std::array<double, 3>{};
      // The transmission's joint, read only for a length or velocity bias (a tendon's id is no joint's).
      const int joint = m_->actuator_trntype[id] == mjTRN_JOINT ? m_->actuator_trnid[2 * id] : -1;
      trn_qpos_[i] = joint >= 0 ? m_->jnt_qposadr[joint] : -1;
      trn_dof_[i] = joint >= 0 ? m_->jnt_dofadr[joint] : -1;
    }
    for (int i = 0; i < ni; ++i)
      if (!driven[i])
        return where(s.plant_line, s.plant_column) + "input '" + Model::input_names[i] +
               "' has no actuator in plant.actuators";
    slip_geom_.assign(m_->ngeom, s.slip_geoms.empty());
    for (const std::string& g : s.slip_geoms) {
      const int id = mj_name2id(m_, mjOBJ_GEOM, g.c_str());
      if (id < 0) return where(s.plant_line, s.plant_column) + "no geom '" + g + "' (plant.slip_geoms) in " + s.mjcf;
      slip_geom_[id] = true;
    }
    if (s.friction > 0)
      for (int g = 0; g < m_->ngeom; ++g)
        if (m_->geom_friction[3 * g] > 0) m_->geom_friction[3 * g] = s.friction;
    m_->opt.enableflags |= mjENBL_ENERGY;
    mj_forward(m_, d_);
    return {};
  }

  const mjModel* model() const noexcept { return m_; }
  mjData* data() noexcept { return d_; }
  const MujocoPlantSpec& spec() const noexcept { return spec_; }
  double timestep() const noexcept { return m_->opt.timestep; }

  // Places the mapped joints at (q, q̇); the joints the spec does not name keep their state.
  void set_state(const Vec<n>& q, const Vec<n>& qdot) noexcept {
    for (int i = 0; i < n; ++i) {
      d_->qpos[qadr_[i]] = (q(i) - offset_[i]) / scale_[i];
      d_->qvel[vadr_[i]] = qdot(i) / scale_[i];
    }
  }

  // The spec's q and q̇ from MuJoCo's state: what the robot's encoders would read.
  void read(Vec<n>& q, Vec<n>& qdot) const noexcept {
    for (int i = 0; i < n; ++i) {
      q(i) = scale_[i] * d_->qpos[qadr_[i]] + offset_[i];
      qdot(i) = scale_[i] * d_->qvel[vadr_[i]];
    }
  }

  // The inputs at the joints to the actuators' controls: the ctrl at which MuJoCo's force
  // gain·ctrl + b0 + b1·length + b2·velocity, times the gear, is u at the present state (for a
  // motor ctrl = u / gear). For a DC motor (ctrl the winding voltage, b2 = −kt·ke/R its back-EMF)
  // this is a driver that sets the voltage for the commanded current; MuJoCo then clips the
  // voltage to ctrlrange (the supply) and the force to forcerange (the current limit), and holds
  // the voltage until the next sample while the wheel's speed, and so the torque, changes.
  void command(const Vec<ni>& u) noexcept {
    for (int i = 0; i < ni; ++i) {
      double force = u(i) / gear_[i] - bias_[i][0];
      if (bias_[i][1] != 0 || bias_[i][2] != 0)
        force -= gear_[i] * (bias_[i][1] * d_->qpos[trn_qpos_[i]] + bias_[i][2] * d_->qvel[trn_dof_[i]]);
      d_->ctrl[actuator_[i]] = force / gain_[i];
    }
  }
  // What MuJoCo applies at the joint, after its own ctrlrange.
  double applied(int i) const noexcept { return d_->actuator_force[actuator_[i]] * gear_[i]; }

  void step() noexcept { mj_step(m_, d_); }

  // Whether MuJoCo has met an unstable or non-finite acceleration since loading, after which
  // mj_step resets the state to the model's initial one: the run is void from there.
  bool unstable() const noexcept {
    return d_->warning[mjWARN_BADQACC].number > 0 || d_->warning[mjWARN_BADQVEL].number > 0 ||
           d_->warning[mjWARN_BADQPOS].number > 0;
  }

  // MuJoCo's kinetic energy ½ q̇ᵀ M(q) q̇ at the present state (armature included).
  double kinetic_energy() noexcept {
    mj_fwdPosition(m_, d_);
    mj_fwdVelocity(m_, d_);
    mj_energyVel(m_, d_);
    return d_->energy[1];
  }

  // Lets the joints the spec does not name (a vertical slide that carries the weight) settle for
  // `duration` seconds with the mapped ones held at (q, q̇) and no command, so the run starts with
  // the contacts loaded.
  void settle(const Vec<n>& q, const Vec<n>& qdot, double duration) noexcept {
    std::fill(d_->ctrl, d_->ctrl + m_->nu, 0.0);
    const long steps = std::lround(duration / m_->opt.timestep);
    for (long k = 0; k < steps; ++k) {
      set_state(q, qdot);
      mj_step(m_, d_);
    }
    set_state(q, qdot);
    d_->time = 0;
    mj_forward(m_, d_);
  }

  // The contacts of the slip geoms that have friction (a frictionless caster does not count).
  ContactState contacts() const noexcept {
    ContactState out;
    for (int c = 0; c < d_->ncon; ++c) {
      const mjContact& k = d_->contact[c];
      if (!(k.friction[0] > 0) || !(slip_geom_[k.geom1] || slip_geom_[k.geom2])) continue;
      ++out.contacts;
      const mjtNum* normal = k.frame;
      double v[3];
      point_velocity(k.geom2, k.pos, v);
      double v1[3];
      point_velocity(k.geom1, k.pos, v1);
      for (int a = 0; a < 3; ++a) v[a] -= v1[a];
      const double vn = v[0] * normal[0] + v[1] * normal[1] + v[2] * normal[2];
      double t2 = 0;
      for (int a = 0; a < 3; ++a) t2 += (v[a] - vn * normal[a]) * (v[a] - vn * normal[a]);
      out.slip = std::max(out.slip, std::sqrt(t2));
      mjtNum f[6];
      mj_contactForce(m_, d_, c, f);
      if (f[0] > 0) out.traction = std::max(out.traction, std::hypot(f[1], f[2]) / (k.friction[0] * f[0]));
    }
    return out;
  }

 private:
  template <std::size_t N>
  static int index_of(const std::array<const char*, N>& names, const std::string& name) noexcept {
    for (std::size_t i = 0; i < N; ++i)
      if (name == names[i]) return static_cast<int>(i);
    return -1;
  }

  std::string where(int line, int column) const {
    std::string out = spec_.spec_file.empty() ? std::string("plant") : spec_.spec_file;
    if (line > 0) out += ":" + std::to_string(line);
    if (line > 0 && column > 0) out += ":" + std::to_string(column);
    return out + ": error: ";
  }

  // The world velocity of the point p moving with geom g's body.
  void point_velocity(int g, const mjtNum* p, double out[3]) const noexcept {
    mjtNum vel[6];  // [angular; linear] at the geom's centre, world-aligned
    mj_objectVelocity(m_, d_, mjOBJ_GEOM, g, vel, 0);
    const mjtNum* c = d_->geom_xpos + 3 * g;
    const double r[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
    out[0] = vel[3] + vel[1] * r[2] - vel[2] * r[1];
    out[1] = vel[4] + vel[2] * r[0] - vel[0] * r[2];
    out[2] = vel[5] + vel[0] * r[1] - vel[1] * r[0];
  }

  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  MujocoPlantSpec spec_;
  std::array<int, n> qadr_{}, vadr_{};
  std::array<double, n> scale_{}, offset_{};
  std::array<int, ni> actuator_{};
  std::array<double, ni> gear_{}, gain_{};
  std::array<std::array<double, 3>, ni> bias_{};
  std::array<int, ni> trn_qpos_{}, trn_dof_{};
  std::vector<bool> slip_geom_;
};

}  // namespace pcdgen
