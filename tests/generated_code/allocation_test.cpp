// check_: the step functions (control + dynamics + integration) allocate nothing. Global
// operator new and malloc are counted; 10^5 steps must leave the counters where they were.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>
#include <pcdgen/controller.hpp>
#include <pcdgen/simulation.hpp>

#include "vertical_coin/vertical_coin.hpp"
#include "vertical_coin_obstacles/vertical_coin_obstacles.hpp"
#include "wmr_formation4/wmr_formation4.hpp"

namespace {
std::atomic<long> allocations{0};
}

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* malloc(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = __libc_malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
// GCC 12 under -fsanitize=address reports free() of a pointer from the replaced operator new as a
// mismatch (-Wmismatched-new-delete), though that operator new allocates with malloc.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

template <class Model>
long allocations_over_steps(pcdgen::Controller controller, int steps) {
  const typename Model::Params P;
  const typename Model::Gains G;
  pcdgen::State<Model> x;
  pcdgen::Vec<Model::n> dq0;
  Model::initial_state(P, G, x.q, dq0);
  x.v.setZero();
  pcdgen::Workspace<Model> w;
  pcdgen::ControllerState<Model> cs;
  Model::targets(P, G, cs.target_pbvc, cs.target_pbsc);
  cs.pbsc.start(P, G, x.q);
  pcdgen::SampleRow<Model> row;
  const long before = allocations.load();
  for (int k = 0; k < steps; ++k) {
    pcdgen::control_step<Model>(P, G, controller, k * 1e-3, x, w, cs, row);
    pcdgen::rk4_step<Model>(P, x, row.c.u, 1e-3, w);
  }
  return allocations.load() - before;
}

TEST(Allocation, CounterSeesAnAllocation) {
  const long before = allocations.load();
  void* volatile p = std::malloc(16);
  std::free(p);
  EXPECT_EQ(allocations.load() - before, 1);
}

TEST(Allocation, NoneInCoinPbvcSteps) {
  EXPECT_EQ(allocations_over_steps<pcdgen_sys_vertical_coin::Model>(pcdgen::Controller::pbvc, 100000), 0);
}
TEST(Allocation, NoneInCoinPbscSteps) {
  EXPECT_EQ(allocations_over_steps<pcdgen_sys_vertical_coin::Model>(pcdgen::Controller::pbsc, 100000), 0);
}
// The coin with two posts: its PBSC switches under the obstacle rule (segment clearances).
TEST(Allocation, NoneInCoinWithPostsPbscSteps) {
  EXPECT_EQ(allocations_over_steps<pcdgen_sys_vertical_coin_obstacles::Model>(pcdgen::Controller::pbsc, 100000), 0);
}
TEST(Allocation, NoneInCoinCancellationSteps) {
  EXPECT_EQ(allocations_over_steps<pcdgen_sys_vertical_coin::Model>(pcdgen::Controller::cancellation, 100000), 0);
}
TEST(Allocation, NoneInFormationCancellationSteps) {
  EXPECT_EQ(allocations_over_steps<pcdgen_sys_wmr_formation4::Model>(pcdgen::Controller::cancellation, 100000), 0);
}
TEST(Allocation, NoneInFormationPbscSteps) {
  EXPECT_EQ(allocations_over_steps<pcdgen_sys_wmr_formation4::Model>(pcdgen::Controller::pbsc, 100000), 0);
}
// Sec. IV-D: the regressor, the adaptation and the sliding term (the formation's Qsr is not zero).
TEST(Allocation, NoneInFormationAdaptivePbvcSteps) {
  EXPECT_EQ(allocations_over_steps<pcdgen_sys_wmr_formation4::Model>(pcdgen::Controller::adaptive_pbvc, 100000), 0);
}
TEST(Allocation, NoneInFormationRobustPbscSteps) {
  EXPECT_EQ(allocations_over_steps<pcdgen_sys_wmr_formation4::Model>(pcdgen::Controller::robust_pbsc, 100000), 0);
}

// The deployable controller (pcdgen/controller.hpp): activate and 10^5 updates, from measured q
// and q̇, with the plant an RK4 the test runs (outside the count), and the pose-only update.
template <class Model>
long allocations_in_control_loop(pcdgen::Controller controller, int steps, bool pose_only) {
  const typename Model::Params P;
  const auto loop = std::make_unique<pcdgen::ControlLoop<Model>>();
  typename pcdgen::ControlLoop<Model>::Config config;
  config.controller = controller;
  loop->configure(config);
  pcdgen::State<Model> x;
  pcdgen::Vec<Model::n> qdot;
  Model::initial_state(P, loop->gains(), x.q, qdot);
  x.v.setZero();
  qdot.setZero();
  pcdgen::Workspace<Model> w;
  typename Model::Kinematics k;
  pcdgen::Vec<Model::ni> u;
  long counted = 0;
  for (int i = 0; i <= steps; ++i) {
    Model::kinematics(P, x.q, k);
    pcdgen::pattern_times(k.S, x.v, qdot);
    const long before = allocations.load();
    if (i == 0)
      loop->activate(0.0, x.q, qdot);
    else if (pose_only)
      loop->update(i * 1e-3, x.q, u);
    else
      loop->update(i * 1e-3, x.q, qdot, u);
    counted += allocations.load() - before;
    if (i > 0) pcdgen::rk4_step<Model>(P, x, u, 1e-3, w);
  }
  return counted;
}

TEST(Allocation, NoneInTheControlLoopOnTheCoin) {
  EXPECT_EQ(allocations_in_control_loop<pcdgen_sys_vertical_coin::Model>(pcdgen::Controller::pbsc, 100000, false), 0);
  EXPECT_EQ(allocations_in_control_loop<pcdgen_sys_vertical_coin::Model>(pcdgen::Controller::pbvc, 100000, true), 0);
}
TEST(Allocation, NoneInTheControlLoopOnTheFormation) {
  using Formation = pcdgen_sys_wmr_formation4::Model;
  EXPECT_EQ(allocations_in_control_loop<Formation>(pcdgen::Controller::pbsc, 100000, false), 0);
  EXPECT_EQ(allocations_in_control_loop<Formation>(pcdgen::Controller::adaptive_pbvc, 100000, false), 0);
}

}  // namespace
