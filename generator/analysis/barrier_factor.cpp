#include "analysis/barrier_factor.hpp"

#include "symbolic/linear_algebra.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::matrix;

// f's gradient and Hessian over s, each entry simplified; entries of coordinates f lacks are 0.
void derivatives_of(const ex& f, const std::vector<GiNaC::symbol>& s, matrix& gradient, matrix& hessian) {
  const auto n = static_cast<unsigned>(s.size());
  gradient = matrix(n, 1);
  hessian = matrix(n, n);
  for (unsigned i = 0; i < n; ++i) {
    if (!f.has(s[i])) continue;
    gradient(i, 0) = simplify(f.diff(s[i]));
    for (unsigned j = 0; j < n; ++j)
      if (gradient(i, 0).has(s[j])) hessian(i, j) = simplify(gradient(i, 0).diff(s[j]));
  }
}

}  // namespace

std::optional<PotentialDerivatives> barrier_factor_derivatives(const Model& model) {
  const ControlGoal& c = model.control;
  if (!c.obstacles || c.obstacles->barriers.empty()) return std::nullopt;
  const ObstacleSetup& o = *c.obstacles;
  ex sum = 0;
  for (const auto& b : o.barriers) sum += 1 / b.beta;
  const ex factor = 1 + o.gain * sum;
  // Structural equality (no expansion): what build_obstacles.cpp formed, unchanged since.
  if (!c.phi_s.is_equal(o.phi0 * factor)) return std::nullopt;

  const unsigned ns = model.ns();
  std::vector<GiNaC::symbol> s;
  for (const auto& x : model.s) s.push_back(as_symbol(x.symbol));
  matrix g0, H0;
  derivatives_of(o.phi0, s, g0, H0);
  // Σ_b ∇β_b/β_b² and Σ_b (∇²β_b/β_b² − 2∇β_b∇β_bᵀ/β_b³), term by term where ∇β_b is nonzero.
  matrix gF(ns, 1), HF(ns, ns);
  for (const auto& b : o.barriers) {
    matrix gb, Hb;
    derivatives_of(b.beta, s, gb, Hb);
    const ex inverse2 = GiNaC::pow(b.beta, -2), inverse3 = GiNaC::pow(b.beta, -3);
    for (unsigned i = 0; i < ns; ++i) {
      if (gb(i, 0).is_zero()) continue;
      gF(i, 0) += gb(i, 0) * inverse2;
      for (unsigned j = 0; j < ns; ++j) {
        if (!Hb(i, j).is_zero()) HF(i, j) += Hb(i, j) * inverse2;
        if (!gb(j, 0).is_zero()) HF(i, j) -= 2 * gb(i, 0) * gb(j, 0) * inverse3;
      }
    }
  }
  PotentialDerivatives out{matrix(ns, 1), matrix(ns, ns), {}};
  const ex minus_gain = -o.gain;
  for (unsigned i = 0; i < ns; ++i) {
    gF(i, 0) *= minus_gain;
    for (unsigned j = 0; j < ns; ++j) HF(i, j) *= minus_gain;
  }
  for (unsigned i = 0; i < ns; ++i) {
    out.gradient(i, 0) = factor * g0(i, 0) + o.phi0 * gF(i, 0);
    for (unsigned j = 0; j < ns; ++j) {
      out.hessian(i, j) = factor * H0(i, j) + g0(i, 0) * gF(j, 0) + gF(i, 0) * g0(j, 0) + o.phi0 * HF(i, j);
      // Structurally zero: every term has a factor that is exactly 0 (each simplified above).
      if (!out.hessian(i, j).is_zero()) out.hessian_pattern.emplace_back(i, j);
    }
  }
  return out;
}

}  // namespace pcdgen
