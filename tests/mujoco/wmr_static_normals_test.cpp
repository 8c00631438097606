// The normal force each spec's traction block states for a wheel (its `normal:` expression, through
// the generated Model::traction()) against the force MuJoCo's contact puts on that wheel's tyre in
// the spec's MJCF, at rest after the chassis has settled onto its contacts (mj_contactForce): the
// built-in plant's traction check and `--traction-limit` judge the robot the MJCF describes only if
// the two agree (docs/physics.md, "The traction-limited command").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "pcdgen/runtime.hpp"
#include "wmr/wmr.hpp"
#include "wmr_experiment3/wmr_experiment3.hpp"
#include "wmr_formation4/wmr_formation4.hpp"

namespace {
using pcdgen::Vec;

// An MJCF and its wheels' tyres, in the order of the spec's traction contacts (robot k's
// r<k>_wheel_right_tyre, r<k>_wheel_left_tyre: right1, left1, right2, ...).
struct Robots {
  std::string mjcf;
  std::vector<std::string> tyres;
};

Robots team(const std::string& mjcf, int agents) {
  Robots r{PCDGEN_SOURCE_DIR "/systems/mjcf/" + mjcf, {}};
  for (int k = 1; k <= agents; ++k) {
    const std::string p = "r" + std::to_string(k);
    r.tyres.push_back(p + "_wheel_right_tyre"), r.tyres.push_back(p + "_wheel_left_tyre");
  }
  return r;
}

// Settles the robots for 2 s with no command (from the MJCF's initial state: the contact loads do
// not depend on where the robots stand) and returns, per tyre, the normal
// force of every contact it takes part in (mj_contactForce's first component is the normal).
std::vector<double> settled_normals(const mjModel* m, mjData* d, const std::vector<std::string>& tyres) {
  std::fill(d->ctrl, d->ctrl + m->nu, 0.0);
  for (int k = 0; k < 2000; ++k) mj_step(m, d);
  mj_forward(m, d);
  std::vector<double> normal(tyres.size(), 0.0);
  for (std::size_t w = 0; w < tyres.size(); ++w) {
    const int geom = mj_name2id(m, mjOBJ_GEOM, tyres[w].c_str());
    EXPECT_GE(geom, 0) << tyres[w];
    for (int c = 0; c < d->ncon; ++c) {
      if (d->contact[c].geom1 != geom && d->contact[c].geom2 != geom) continue;
      mjtNum f[6];
      mj_contactForce(m, d, c, f);
      normal[w] += f[0];
    }
  }
  return normal;
}

template <class Model>
void expect_static_normals(const Robots& robots) {
  // The spec's N at rest: Model::traction's normal output at zero velocity, acceleration and input.
  const typename Model::Params P;
  Vec<Model::n> q = Vec<Model::n>::Zero();
  Vec<Model::nv> v = Vec<Model::nv>::Zero(), dv = Vec<Model::nv>::Zero();
  Vec<Model::ni> u = Vec<Model::ni>::Zero();
  Vec<Model::contact_count> force2, spec_normal;
  Model::traction(P, q, v, dv, u, force2, spec_normal);
  ASSERT_EQ(static_cast<std::size_t>(Model::contact_count), robots.tyres.size());

  char error[1000] = "";
  mjModel* m = mj_loadXML(robots.mjcf.c_str(), nullptr, error, sizeof error);
  ASSERT_NE(m, nullptr) << error;
  mjData* d = mj_makeData(m);
  const std::vector<double> mujoco_normal = settled_normals(m, d, robots.tyres);
  // At rest the forces only carry the weight: MuJoCo's contacts must sum to the total, the
  // wheels' and the casters' together (an independent check that the settling finished).
  double total = 0, weight = 0;
  for (int c = 0; c < d->ncon; ++c) {
    mjtNum f[6];
    mj_contactForce(m, d, c, f);
    total += f[0];
  }
  for (int b = 1; b < m->nbody; ++b) weight += m->body_mass[b] * -m->opt.gravity[2];
  EXPECT_NEAR(total, weight, 1e-6 * weight);
  double spec_sum = 0;
  for (std::size_t w = 0; w < robots.tyres.size(); ++w) {
    const double expected = spec_normal(static_cast<int>(w));
    EXPECT_GT(expected, 0) << Model::contact_names[w];
    EXPECT_NEAR(mujoco_normal[w], expected, 0.03 * expected)
        << Model::contact_names[w] << " (" << robots.tyres[w] << "): MuJoCo " << mujoco_normal[w] << " N, spec "
        << expected << " N";
    spec_sum += expected;
  }
  // The casters carry the rest: the wheels carry less than the weight (a spec with N = m g/2 on
  // each wheel would claim all of it).
  EXPECT_LT(spec_sum, 0.9 * weight);
  mj_deleteData(d);
  mj_deleteModel(m);
}

TEST(MujocoStaticNormals, FormationWheelsCarryTheSpecsNormalForce) {
  expect_static_normals<pcdgen_sys_wmr_formation4::Model>(team("wmr_formation4.xml", 4));
}

TEST(MujocoStaticNormals, ExperimentWheelsCarryTheSpecsNormalForce) {
  expect_static_normals<pcdgen_sys_wmr_experiment3::Model>(team("wmr_experiment3.xml", 3));
}

TEST(MujocoStaticNormals, SingleWmrWheelsCarryTheSpecsNormalForce) {
  expect_static_normals<pcdgen_sys_wmr::Model>(
      Robots{PCDGEN_SOURCE_DIR "/systems/mjcf/wmr.xml", {"wheel_right_tyre", "wheel_left_tyre"}});
}
}  // namespace
