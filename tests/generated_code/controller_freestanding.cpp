// A robot's firmware in miniature: the controller with nothing but Eigen and the generated header,
// built with -fno-exceptions -fno-rtti (controller_freestanding_test.sh). Exit 0 when a few updates
// give finite commands within the spec's 20 N m limits and a bad measurement gives zero, for the
// coin and for the coin with two posts (whose PBSC carries the obstacle rule and its tables).
#include <pcdgen/controller.hpp>

#include "vertical_coin/vertical_coin.hpp"
#include "vertical_coin_obstacles/vertical_coin_obstacles.hpp"

static pcdgen::ControlLoop<pcdgen_sys_vertical_coin::Model> coin;  // static storage, as on a microcontroller
static pcdgen::ControlLoop<pcdgen_sys_vertical_coin_obstacles::Model> posts;

template <class Model>
int run(pcdgen::ControlLoop<Model>& loop) {
  typename pcdgen::ControlLoop<Model>::Config config;
  config.controller = pcdgen::Controller::pbsc;
  loop.configure(config);
  pcdgen::Vec<Model::n> q, qdot;
  Model::initial_state(config.parameters, loop.gains(), q, qdot);
  if (loop.activate(0.0, q, qdot) != pcdgen::control_ok) return 1;
  pcdgen::Vec<Model::ni> u;
  for (int k = 0; k < 10; ++k) {
    if (loop.update(k * 1e-3, q, qdot, u) & pcdgen::control_refused) return 2;
    if (!u.allFinite() || u.cwiseAbs().maxCoeff() > 20.0) return 3;
  }
  q(0) = __builtin_nan("");
  if (loop.update(10e-3, q, qdot, u) != pcdgen::control_non_finite_input || !u.isZero(0.0)) return 4;
  return 0;
}

int main() {
  if (const int status = run(coin)) return status;
  if (const int status = run(posts)) return 10 + status;
  return 0;
}
