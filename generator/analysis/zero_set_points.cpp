#include "analysis/zero_set_points.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "symbolic/canonical_order.hpp"

namespace pcdgen::zero_set_detail {

using GiNaC::ex;
constexpr double pi = 3.141592653589793;

double evaluate_at(const ex& e, const Prepared& p, const Point& z) {
  GiNaC::exmap at;
  for (std::size_t i = 0; i < p.variables.size(); ++i) at[p.variables[i].symbol] = z[i];
  const ex v = canonical_evalf(e, at);
  return GiNaC::is_a<GiNaC::numeric>(v) ? GiNaC::ex_to<GiNaC::numeric>(v).to_double() : NAN;
}

// The d-th and the largest singular value of the spanning vectors at z.
static std::pair<double, double> singular_values(const Prepared& p, const Point& z) {
  Eigen::MatrixXd a(p.dimension, p.columns.size());
  for (std::size_t j = 0; j < p.columns.size(); ++j)
    for (unsigned i = 0; i < p.dimension; ++i) a(i, j) = evaluate_at(p.columns[j][i], p, z);
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(a).singularValues();
  if (sv.size() == 0) return {0, 0};
  return {sv(sv.size() - 1), sv(0)};
}

// Rank below d at z: the d-th singular value vanishes, relative to the entries' size or absolutely
// (on a component where every entry vanishes, all singular values are rounding noise).
static bool drops_at(const Prepared& p, const Point& z, double& ratio) {
  const auto [low, high] = singular_values(p, z);
  ratio = high > 0 ? low / high : 0;
  return low <= 1e-9 * std::max(1.0, high);
}

// Full rank at w: the d-th singular value clearly above rounding, relative to the largest.
static bool full_at(const Prepared& p, const Point& w, double& ratio) {
  const auto [low, high] = singular_values(p, w);
  ratio = high > 0 ? low / high : 0;
  return high > 0 && ratio > 1e-7;
}

// The equations of a component plus S² + C² = 1: Gauss–Newton with minimal-norm steps from a
// start, which lands on a nearby point of a positive-dimensional component.
std::optional<Point> newton_onto(const Prepared& p, const std::vector<ex>& equations, Point z) {
  const std::size_t n = z.size(), m = equations.size();
  std::vector<std::vector<ex>> jac(m, std::vector<ex>(n));
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < n; ++j) jac[i][j] = equations[i].diff(p.variables[j].symbol);
  for (int iteration = 0; iteration < 60; ++iteration) {
    Eigen::VectorXd f(m);
    Eigen::MatrixXd J(m, n);
    for (std::size_t i = 0; i < m; ++i) {
      f(i) = evaluate_at(equations[i], p, z);
      for (std::size_t j = 0; j < n; ++j) J(i, j) = evaluate_at(jac[i][j], p, z);
    }
    if (!f.allFinite() || !J.allFinite()) return std::nullopt;
    if (f.lpNorm<Eigen::Infinity>() < 1e-13) return z;
    const Eigen::VectorXd step = J.completeOrthogonalDecomposition().solve(f);
    for (std::size_t j = 0; j < n; ++j) z[j] -= step(j);
    if (step.lpNorm<Eigen::Infinity>() > 1e6) return std::nullopt;
  }
  return std::nullopt;
}

static double angle_of(const Prepared& p, const Point& z, std::size_t sine_index) {
  const unsigned angle = p.variables[sine_index].angle;
  for (std::size_t j = 0; j < p.variables.size(); ++j)
    if (p.variables[j].kind == RingVariable::Kind::cosine && p.variables[j].angle == angle)
      return std::atan2(z[sine_index], z[j]);
  return 0;
}

void align_mixed(const Prepared& p, Point& z) {
  for (std::size_t j = 0; j < p.variables.size(); ++j) {
    const auto& v = p.variables[j];
    if (v.kind != RingVariable::Kind::plain || !v.mixed) continue;
    for (std::size_t i = 0; i < p.variables.size(); ++i)
      if (p.variables[i].kind == RingVariable::Kind::sine && p.variables[i].angle == v.angle) {
        // The shift nearest to x among those inside the bounds, if any is.
        const double theta = angle_of(p, z, i), k0 = std::round((z[j] - theta) / (2 * pi));
        double best = theta + 2 * pi * k0;
        if (v.bounded && (best < v.lower || best > v.upper)) {
          double distance = INFINITY;
          for (double k = k0 - 3; k <= k0 + 3; ++k)
            if (const double x = theta + 2 * pi * k; x >= v.lower && x <= v.upper && std::abs(x - z[j]) < distance)
              best = x, distance = std::abs(x - z[j]);
        }
        z[j] = best;
      }
  }
}

bool inside_bounds(const Prepared& p, const Point& z) {
  for (std::size_t j = 0; j < p.variables.size(); ++j) {
    const auto& v = p.variables[j];
    if (v.kind == RingVariable::Kind::cosine || !v.bounded) continue;
    double x = v.kind == RingVariable::Kind::sine ? angle_of(p, z, j) : z[j];
    if (v.kind == RingVariable::Kind::sine)  // an angle is inside if some 2π-shift of it is
      while (x < v.lower - 1e-9 && x + 2 * pi <= v.upper + 1e-9) x += 2 * pi;
    if (v.kind == RingVariable::Kind::sine)
      while (x > v.upper + 1e-9 && x - 2 * pi >= v.lower - 1e-9) x -= 2 * pi;
    if (x < v.lower - 1e-9 || x > v.upper + 1e-9) return false;
  }
  return true;
}

std::string number_text(double v) {
  if (std::abs(v) < 1e-12) return "0";
  for (int k : {1, 2, 3, 4, 6})
    for (int sgn : {1, -1})
      if (std::abs(v - sgn * pi / k) < 1e-12)
        return fmt::format("{}pi{}", sgn < 0 ? "-" : "", k > 1 ? "/" + std::to_string(k) : "");
  if (std::abs(std::abs(v) - 2 * pi / 3) < 1e-12) return v < 0 ? "-2*pi/3" : "2*pi/3";
  if (std::abs(std::abs(v) - 3 * pi / 4) < 1e-12) return v < 0 ? "-3*pi/4" : "3*pi/4";
  if (std::abs(std::abs(v) - 5 * pi / 6) < 1e-12) return v < 0 ? "-5*pi/6" : "5*pi/6";
  return fmt::format("{:.6g}", v);
}

std::string point_text(const Prepared& p, const Point& z) {
  std::string out;
  for (std::size_t j = 0; j < p.variables.size(); ++j) {
    const auto& v = p.variables[j];
    if (v.kind == RingVariable::Kind::cosine || (v.kind == RingVariable::Kind::sine && v.mixed)) continue;
    const double x = v.kind == RingVariable::Kind::sine ? angle_of(p, z, j) : z[j];
    out += fmt::format("{}{} = {}", out.empty() ? "" : ", ", v.name, number_text(x));
  }
  return out;
}

// Deterministic starting points: inside the bounds, angles all round the circle.
std::vector<Point> starts(const Prepared& p, int count) {
  std::vector<Point> out;
  unsigned state = 12345u;
  auto uniform = [&] {
    state = state * 1103515245u + 12345u;
    return ((state >> 8) & 0xffff) / 65535.0;
  };
  for (int k = 0; k < count; ++k) {
    Point z(p.variables.size());
    for (std::size_t j = 0; j < p.variables.size(); ++j) {
      const auto& v = p.variables[j];
      if (v.kind == RingVariable::Kind::cosine) continue;
      const double lo = v.bounded ? v.lower : (v.kind == RingVariable::Kind::sine ? -pi : -2.0);
      const double hi = v.bounded ? v.upper : (v.kind == RingVariable::Kind::sine ? pi : 2.0);
      const double x = lo + (hi - lo) * uniform();
      if (v.kind == RingVariable::Kind::plain) {
        z[j] = x;
      } else {
        z[j] = std::sin(x);
        for (std::size_t i = 0; i < p.variables.size(); ++i)
          if (p.variables[i].kind == RingVariable::Kind::cosine && p.variables[i].angle == v.angle) z[i] = std::cos(x);
      }
    }
    align_mixed(p, z);
    out.push_back(z);
  }
  return out;
}

// Off the component but close to z: each coordinate (each angle) moved by about `scale`.
static Point nearby(const Prepared& p, const Point& z, int variant, double scale) {
  Point w = z;
  const double pattern[] = {0.7, -0.4, 0.55, -0.85, 0.3, 0.95, -0.6, 0.45};
  for (std::size_t j = 0; j < p.variables.size(); ++j) {
    const auto& v = p.variables[j];
    const double d = scale * pattern[(j + static_cast<std::size_t>(variant)) % 8];
    if (v.kind == RingVariable::Kind::plain) {
      w[j] = z[j] + d * (1 + std::abs(z[j]));
    } else if (v.kind == RingVariable::Kind::sine) {
      const double theta = angle_of(p, z, j) + d;
      w[j] = std::sin(theta);
      for (std::size_t i = 0; i < p.variables.size(); ++i)
        if (p.variables[i].kind == RingVariable::Kind::cosine && p.variables[i].angle == v.angle)
          w[i] = std::cos(theta);
    }
  }
  align_mixed(p, w);
  return w;
}

std::string confirm(const Prepared& p, const std::vector<ex>& generators, const Point& z, bool& confirmed) {
  double on = 0, off = 0;
  confirmed = false;
  if (!drops_at(p, z, on))
    return fmt::format("not confirmed: at {} the smallest/largest singular value is {:.2e}", point_text(p, z), on);
  // Flat minors (r⁶ near the origin) need a larger step before the rank shows.
  for (int variant = 0; variant < 8; ++variant) {
    const Point w = nearby(p, z, variant % 4, variant < 4 ? 1e-2 : 1e-1);
    double residual = 0;
    for (const auto& g : generators) residual = std::max(residual, std::abs(evaluate_at(g, p, w)));
    if (residual < 1e-8) continue;  // still on the component
    if (full_at(p, w, off)) {
      confirmed = true;
      return fmt::format("rank drops at {} (σmin/σmax = {:.1e}); full at {} (σmin/σmax = {:.1e})", point_text(p, z), on,
                         point_text(p, w), off);
    }
  }
  return fmt::format("not confirmed: rank drops at {} but no nearby point of full rank was found", point_text(p, z));
}

// Real roots of a univariate rational polynomial, numerically (companion matrix, then Newton).
std::vector<double> real_roots(const ex& poly, const GiNaC::symbol& x) {
  const ex f = poly.expand();
  const int d = f.degree(x);
  std::vector<double> out;
  if (d <= 0) return out;
  std::vector<double> c(static_cast<std::size_t>(d) + 1);
  for (int k = 0; k <= d; ++k) c[static_cast<std::size_t>(k)] = GiNaC::ex_to<GiNaC::numeric>(f.coeff(x, k)).to_double();
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(d, d);
  for (int k = 0; k < d; ++k)
    companion(0, k) = -c[static_cast<std::size_t>(d - 1 - k)] / c[static_cast<std::size_t>(d)];
  for (int k = 1; k < d; ++k) companion(k, k - 1) = 1;
  const Eigen::VectorXcd roots = companion.eigenvalues();
  for (int k = 0; k < d; ++k) {
    if (std::abs(roots(k).imag()) > 1e-6 * (1 + std::abs(roots(k)))) continue;
    double r = roots(k).real();
    for (int it = 0; it < 30; ++it) {  // polish on f
      double value = 0, slope = 0;
      for (int j = d; j >= 0; --j) slope = slope * r + value, value = value * r + c[static_cast<std::size_t>(j)];
      if (slope == 0) break;
      r -= value / slope;
    }
    if (std::none_of(out.begin(), out.end(), [&](double q) { return std::abs(q - r) < 1e-9 * (1 + std::abs(r)); }))
      out.push_back(r);
  }
  return out;
}

// Smooth point of a component of dimension d: the generators' Jacobian has rank n − d there, so
// (implicit functions) the real points near it form a d-dimensional piece.
bool smooth_point(const Prepared& p, const std::vector<ex>& generators, const Point& z, int dimension) {
  const std::size_t n = p.variables.size();
  Eigen::MatrixXd J(generators.size(), n);
  for (std::size_t i = 0; i < generators.size(); ++i)
    for (std::size_t j = 0; j < n; ++j) J(i, j) = evaluate_at(generators[i].diff(p.variables[j].symbol), p, z);
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues();
  long rank = 0;
  for (long i = 0; i < sv.size(); ++i)
    rank += sv(i) > 1e-5 * std::max(1.0, sv(0));  // Newton stops near a singular point with a Jacobian of ~√residual
  return rank == static_cast<long>(n) - dimension;
}

}  // namespace pcdgen::zero_set_detail
