#include "analysis/navigation.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include "analysis/compiled_expression.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;

// Exact values of the parameters and gains (the spec's decimals as rationals), so the quadratic
// form's test below is a proof and not a floating-point estimate.
GiNaC::exmap exact_values(const Model& model) {
  GiNaC::exmap values;
  for (const auto& p : model.parameters) values[p.name.symbol] = obstacle_rational(p.value);
  for (const auto& g : model.control.gains) values[g.name.symbol] = obstacle_rational(g.value);
  return values;
}

std::string text_of(const ex& e) {
  std::ostringstream out;
  out << e;
  return out.str();
}

// All principal minors ≥ 0 (semidefinite) and the leading ones > 0 (definite), exactly.
void decide_quadratic(const Model& model, NavigationAnalysis& out) {
  const ObstacleSetup& o = *model.control.obstacles;
  const unsigned n = model.ns();
  const GiNaC::exmap values = exact_values(model);
  const ex phi0 = o.phi0.subs(values);
  GiNaC::matrix H(n, n);
  GiNaC::exmap at_goal;
  for (unsigned i = 0; i < n; ++i) at_goal[model.s[i].symbol] = model.control.target[i].subs(values);
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) {
      H(i, j) = phi0.diff(model.s[i].symbol).diff(model.s[j].symbol).expand();
      if (!GiNaC::is_a<GiNaC::numeric>(H(i, j)) || !GiNaC::ex_to<GiNaC::numeric>(H(i, j)).is_rational()) {
        out.nonnegative_evidence = fmt::format(
            "ϕ₀ is not a quadratic form with constant rational Hessian "
            "(∂²ϕ₀/∂{}∂{} = {}); positivity is not decided",
            model.s[i].name, model.s[j].name, text_of(H(i, j)));
        return;
      }
    }
  auto quadratic_about = [&](const GiNaC::exmap& centre) {
    ex q = 0;
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < n; ++j)
        q += H(i, j) / 2 * (model.s[i].symbol - centre.at(model.s[i].symbol)) *
             (model.s[j].symbol - centre.at(model.s[j].symbol));
    return q;
  };
  bool about_goal = (phi0 - quadratic_about(at_goal)).expand().is_zero();
  // A formation's ϕ₀ vanishes at its offsets, not at the (floating) target: a stationary point
  // s* from H s* = −∇ϕ₀(0), exactly (free directions of a singular H set to 0).
  const bool floating = std::find(model.control.target_given.begin(), model.control.target_given.begin() + n, false) !=
                        model.control.target_given.begin() + n;
  if (!about_goal && floating) {
    GiNaC::exmap origin;
    for (unsigned i = 0; i < n; ++i) origin[model.s[i].symbol] = 0;
    GiNaC::matrix unknowns(n, 1), rhs(n, 1);
    std::vector<GiNaC::symbol> fresh(n);
    for (unsigned i = 0; i < n; ++i) {
      unknowns(i, 0) = fresh[i];
      rhs(i, 0) = -phi0.diff(model.s[i].symbol).subs(origin);
    }
    try {
      const GiNaC::matrix solution = H.solve(unknowns, rhs);
      GiNaC::exmap free_to_zero;
      for (const auto& f : fresh) free_to_zero[f] = 0;
      for (unsigned i = 0; i < n; ++i) at_goal[model.s[i].symbol] = solution(i, 0).subs(free_to_zero).expand();
      about_goal = (phi0 - quadratic_about(at_goal)).expand().is_zero();
    } catch (const std::runtime_error&) {  // inconsistent: ϕ₀ has no stationary point
    }
  }
  if (!about_goal) {
    out.nonnegative_evidence =
        "ϕ₀ is quadratic but not ½(s − s_d)ᵀH(s − s_d): its value or gradient at s_d is not zero; not decided";
    return;
  }
  for (unsigned i = 0; i < n; ++i) {
    const ex v = at_goal[model.s[i].symbol].evalf();
    if (GiNaC::is_a<GiNaC::numeric>(v)) out.zero.push_back(GiNaC::ex_to<GiNaC::numeric>(v).to_double());
  }
  if (out.zero.size() != n) out.zero.clear();
  if (n > 12) {
    out.nonnegative_evidence = "ϕ₀ is a quadratic form in more than 12 coordinates; its minors are not enumerated";
    return;
  }
  bool definite = true, semidefinite = true;
  for (unsigned k = 1; k <= n; ++k) {
    GiNaC::matrix lead(k, k);
    for (unsigned i = 0; i < k; ++i)
      for (unsigned j = 0; j < k; ++j) lead(i, j) = H(i, j);
    definite &= GiNaC::ex_to<GiNaC::numeric>(lead.determinant()).is_positive();
  }
  for (std::uint32_t mask = 1; mask < (1u << n) && semidefinite; ++mask) {
    std::vector<unsigned> rows;
    for (unsigned i = 0; i < n; ++i)
      if (mask & (1u << i)) rows.push_back(i);
    GiNaC::matrix sub(rows.size(), rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i)
      for (std::size_t j = 0; j < rows.size(); ++j) sub(i, j) = H(rows[i], rows[j]);
    semidefinite &= !GiNaC::ex_to<GiNaC::numeric>(sub.determinant()).is_negative();
  }
  const std::string factor = fmt::format(
      "k_o = {} > 0 and each of the {} barriers β > 0 in the free space, so "
      "1 + k_o Σ 1/β ≥ 1 there",
      o.spec.gain, o.barriers.size());
  if (definite) {
    out.nonnegative = "proved";
    out.zero_set_dimension = 0;
    out.nonnegative_evidence =
        "ϕ₀ = ½(s − s_d)ᵀH(s − s_d) exactly, H positive definite (leading principal minors > "
        "0, exact rationals); " +
        factor + ": ϕs ≥ 0 with its only zero at s_d";
  } else if (semidefinite) {
    out.nonnegative = "proved";
    out.zero_set_dimension = static_cast<int>(n) - static_cast<int>(H.rank());
    out.nonnegative_evidence = fmt::format(
        "ϕ₀ = ½(s − s_d)ᵀH(s − s_d) exactly, H positive semidefinite (every "
        "principal minor ≥ 0) of rank {}; {}: ϕs ≥ 0, zero on s_d + null(H) (the "
        "formation's translations, dimension {}) within the free space",
        H.rank(), factor, out.zero_set_dimension);
  } else {
    out.nonnegative_evidence = "H of ϕ₀ has a negative principal minor: ϕ₀ takes negative values; not decided";
  }
}

// A deterministic generator (no std::random distributions: their output differs between
// standard libraries, and the report must not).
struct Lcg {
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  double uniform() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  }
};

}  // namespace

bool is_spurious_minimum(const NavigationCriticalPoint& p) { return p.index == 0 && p.phi > 1e-9; }

NavigationAnalysis analyse_navigation(const Model& model) {
  NavigationAnalysis out;
  if (!model.control.obstacles) return out;
  out.present = true;
  const ObstacleSetup& o = *model.control.obstacles;
  decide_quadratic(model, out);
  const unsigned n = model.ns();
  const GiNaC::exmap values = model.parameter_values();
  std::vector<GiNaC::symbol> vars;
  for (const auto& s : model.s) vars.push_back(GiNaC::ex_to<GiNaC::symbol>(s.symbol));
  std::vector<double> goal(n);
  for (unsigned i = 0; i < n; ++i) {
    const ex v = model.control.target[i].subs(values).evalf();
    goal[i] = GiNaC::is_a<GiNaC::numeric>(v) ? GiNaC::ex_to<GiNaC::numeric>(v).to_double() : 0;
  }
  out.clearance_at_goal = clearances(o, (out.zero.empty() ? goal : out.zero).data());
  if (n > 16) {
    out.not_searched_reason =
        fmt::format("{} shape-free coordinates s: the Hessian's {} entries are not derived", n, n * n);
    return out;
  }
  out.searched = true;
  const ex phi = model.control.phi_s.subs(values);
  const CompiledExpression value(phi, vars);
  std::vector<CompiledExpression> gradient;
  std::vector<ex> dphi;
  for (unsigned i = 0; i < n; ++i) {
    dphi.push_back(phi.diff(vars[i]));
    gradient.emplace_back(dphi.back(), vars);
  }
  std::vector<CompiledExpression> hessian(n * n);
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = i; j < n; ++j)
      hessian[i * n + j] = hessian[j * n + i] = CompiledExpression(dphi[i].diff(vars[j]), vars);
  std::vector<CompiledExpression> barriers;
  for (const auto& b : o.barriers) barriers.emplace_back(b.beta.subs(values), vars);
  const auto& box = o.spec.workspace;
  auto free = [&](const Eigen::VectorXd& x) {
    for (const auto& [i, j] : o.position)
      if (!(x[i] >= box[0][0] && x[i] <= box[0][1] && x[j] >= box[1][0] && x[j] <= box[1][1])) return false;
    for (const auto& b : barriers)
      if (!(b(x.data()) > 0)) return false;
    return x.allFinite();
  };
  auto grad = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd g(n);
    for (unsigned i = 0; i < n; ++i) g[i] = gradient[i](x.data());
    return g;
  };
  auto hess = [&](const Eigen::VectorXd& x) {
    Eigen::MatrixXd h(n, n);
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < n; ++j) h(i, j) = hessian[i * n + j](x.data());
    return h;
  };
  // Starts: a 12 × 12 grid of the workspace for one robot, 240 draws for several; every other
  // coordinate of s starts at its goal value.
  std::vector<Eigen::VectorXd> starts;
  Lcg lcg;
  const Eigen::VectorXd at_goal = Eigen::Map<const Eigen::VectorXd>(goal.data(), n);
  if (o.position.size() == 1) {
    for (int a = 0; a < 12; ++a)
      for (int b = 0; b < 12; ++b) {
        Eigen::VectorXd x = at_goal;
        x[o.position[0][0]] = box[0][0] + (a + 0.5) / 12 * (box[0][1] - box[0][0]);
        x[o.position[0][1]] = box[1][0] + (b + 0.5) / 12 * (box[1][1] - box[1][0]);
        starts.push_back(x);
      }
  } else {
    for (int k = 0; k < 240; ++k) {
      Eigen::VectorXd x = at_goal;
      for (const auto& [i, j] : o.position) {
        x[i] = box[0][0] + lcg.uniform() * (box[0][1] - box[0][0]);
        x[j] = box[1][0] + lcg.uniform() * (box[1][1] - box[1][0]);
      }
      starts.push_back(x);
    }
  }
  // Newton on ∇ϕs = 0 from x: minimal-norm steps (a formation's potential has a singular Hessian
  // everywhere), backtracking on ‖∇ϕs‖ without leaving the free space.
  auto newton = [&](Eigen::VectorXd& x, Eigen::VectorXd& g) {
    for (int it = 0; it < 200; ++it) {
      const Eigen::MatrixXd h = hess(x);
      const Eigen::VectorXd step = h.completeOrthogonalDecomposition().solve(-g);
      if (!step.allFinite()) return false;
      double alpha = 1;
      bool moved = false;
      for (int k = 0; k < 40; ++k, alpha /= 2) {
        const Eigen::VectorXd y = x + alpha * step;
        if (!free(y)) continue;
        const Eigen::VectorXd gy = grad(y);
        if (gy.allFinite() && gy.norm() < (1 - 1e-4 * alpha) * g.norm()) {
          x = y, g = gy, moved = true;
          break;
        }
      }
      if (g.norm() < 1e-10 * std::max(1.0, std::fabs(value(x.data())))) return true;
      if (!moved) return false;
    }
    return false;
  };
  // A descent on ϕs that stays in the free space: Newton's basins are not the gradient flow's, and
  // a minimum whose basin of ∇ϕs = 0 holds no start is still reached by descending from one.
  // Steps along −Σ vᵢ(vᵢ·∇ϕs)/|λᵢ| over the Hessian's eigenpairs (a Newton step where the
  // Hessian is positive definite, so convergence into a minimum is fast; the sign of a negative
  // curvature flipped, so a saddle repels), with eigenvalues within 1e-7 of the largest (a
  // formation's translations) scaled by the largest instead: the gradient there is zero, and a
  // step along it must stay bounded. Each step is at most a quarter of the workspace's narrower
  // side, its positions clipped to the workspace, and halved until it is free and decreases ϕs
  // by the Armijo fraction; if no multiple of it does, the steepest descent direction is tried.
  const double reach = 0.25 * std::min(box[0][1] - box[0][0], box[1][1] - box[1][0]);
  auto clip = [&](Eigen::VectorXd y) {
    for (const auto& [i, j] : o.position) {
      y[i] = std::clamp(y[i], box[0][0], box[0][1]);
      y[j] = std::clamp(y[j], box[1][0], box[1][1]);
    }
    return y;
  };
  auto descend = [&](Eigen::VectorXd& x, Eigen::VectorXd& g) {
    double f = value(x.data());
    for (int it = 0; it < 150; ++it) {
      if (g.norm() < 1e-8 * std::max(1.0, f)) return;
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(hess(x));
      Eigen::VectorXd newton_like = -g;
      if (eig.info() == Eigen::Success && eig.eigenvalues().allFinite()) {
        const Eigen::VectorXd& lambda = eig.eigenvalues();
        const double largest = lambda.cwiseAbs().maxCoeff();
        const double tol = 1e-7 * std::max(1.0, largest);
        newton_like.setZero();
        for (unsigned i = 0; i < n; ++i) {
          const Eigen::VectorXd v = eig.eigenvectors().col(i);
          newton_like -= v * (v.dot(g) / (std::fabs(lambda[i]) > tol ? std::fabs(lambda[i]) : std::max(1.0, largest)));
        }
      }
      bool moved = false;
      for (Eigen::VectorXd d : {newton_like, Eigen::VectorXd(-g)}) {
        if (!d.allFinite() || !(d.dot(g) < 0)) continue;
        if (d.norm() > reach) d *= reach / d.norm();
        double alpha = 1;
        for (int k = 0; k < 40 && !moved; ++k, alpha /= 2) {
          const Eigen::VectorXd y = clip(x + alpha * d);
          if (!free(y)) continue;
          const double fy = value(y.data());
          if (fy <= f + 1e-4 * g.dot(y - x) && fy < f) {
            const Eigen::VectorXd gy = grad(y);
            if (!gy.allFinite()) continue;
            x = y, f = fy, g = gy, moved = true;
          }
        }
        if (moved) break;
      }
      if (!moved) return;
    }
  };
  // Classify a converged point by its Hessian's eigenvalues and list it unless it is known;
  // returns whether it was listed.
  auto record = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& g, const char* found_by) {
    bool known = false;
    for (const auto& p : out.points) known |= (Eigen::Map<const Eigen::VectorXd>(p.s.data(), n) - x).norm() < 1e-6;
    if (known) return false;
    NavigationCriticalPoint p;
    p.s.assign(x.data(), x.data() + n);
    p.phi = value(x.data());
    p.gradient_norm = g.norm();
    p.found_by = found_by;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(hess(x));
    const Eigen::VectorXd lambda = eig.eigenvalues();
    const double tol = 1e-7 * std::max(1.0, lambda.cwiseAbs().maxCoeff());
    for (unsigned i = 0; i < n; ++i) {
      p.eigenvalues.push_back(lambda[i]);
      if (lambda[i] < -tol) ++p.index;
      if (std::fabs(lambda[i]) <= tol) ++p.degenerate;
    }
    p.kind = p.degenerate > 0                 ? (p.index == 0 ? "degenerate minimum" : "degenerate saddle")
             : p.index == 0                   ? "minimum"
             : p.index == static_cast<int>(n) ? "maximum"
                                              : "saddle";
    // The zero set of a formation's potential is a family (its translations): one entry stands for it.
    bool zero_listed = false;
    for (const auto& q : out.points) zero_listed |= q.phi < 1e-9 && q.index == 0;
    if (p.kind == "degenerate minimum" && p.phi < 1e-9 && zero_listed) return false;
    // Other degenerate points of a formation come in families of translates: one of each (same
    // index, same ϕs to 1e-6) stands for it.
    bool translate = false;
    for (const auto& q : out.points)
      translate |= p.degenerate > 0 && q.degenerate > 0 && q.index == p.index &&
                   std::fabs(q.phi - p.phi) <= 1e-6 * std::max(1.0, std::fabs(p.phi));
    if (translate) {
      ++out.translates;
      return false;
    }
    p.clearances = clearances(o, p.s.data());
    out.points.push_back(std::move(p));
    return true;
  };
  std::vector<Eigen::VectorXd> free_starts;
  for (const auto& x : starts)
    if (free(x)) free_starts.push_back(x);
  out.starts = static_cast<int>(free_starts.size());
  for (auto x : free_starts) {
    Eigen::VectorXd g = grad(x);
    if (!newton(x, g)) continue;
    ++out.converged;
    record(x, g, "newton");
  }
  for (auto x : free_starts) {
    Eigen::VectorXd g = grad(x);
    if (!g.allFinite()) continue;
    descend(x, g);
    if (!newton(x, g)) continue;
    ++out.descent_converged;
    out.descent_new += record(x, g, "descent");
  }
  auto by_phi = [](const auto& a, const auto& b) { return a.phi < b.phi; };
  std::sort(out.points.begin(), out.points.end(), by_phi);
  out.spurious_minima = static_cast<int>(std::count_if(out.points.begin(), out.points.end(), is_spurious_minimum));
  out.saddles =
      static_cast<int>(std::count_if(out.points.begin(), out.points.end(), [](const auto& p) { return p.index > 0; }));
  // Twenty are listed: the minima first (a trap must not be left out for a lower saddle), then
  // the lowest others, all by ϕs ascending.
  if (out.points.size() > 20) {
    std::stable_partition(out.points.begin(), out.points.end(), [](const auto& p) { return p.index == 0; });
    out.points_left_out = out.points.size() - 20;
    out.points.resize(20);
    std::sort(out.points.begin(), out.points.end(), by_phi);
  }
  return out;
}

}  // namespace pcdgen
