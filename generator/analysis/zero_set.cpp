#include "analysis/zero_set.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "io/subprocess.hpp"
#include "symbolic/real_algebra.hpp"
#include "symbolic/simplify.hpp"
#include "symbolic/text.hpp"
#include "symbolic/trig_polynomial.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
constexpr double pi = 3.141592653589793;

std::string poly_text(const ex& e) {
  std::ostringstream os;
  os << GiNaC::dflt << e;
  return os.str();
}

double binomial(unsigned n, unsigned k) {
  double b = 1;
  for (unsigned i = 1; i <= k; ++i) b = b * (n - k + i) / i;
  return b;
}

// A problem in ring form: the spanning vectors as the columns of a polynomial matrix.
struct Prepared {
  std::unique_ptr<TrigRing> ring;
  std::vector<std::vector<ex>> columns;  // polynomial, denominators cleared column by column
  std::vector<std::vector<ex>> exclude;  // polynomial, like columns
  std::vector<RingVariable> variables;
  unsigned dimension = 0, exclude_dimension = 0;
  int batch_index = -1;  // position in the Singular script, -1 when decided without it
  ZeroSet result;
};

// A few maximal minors, each reduced with the trigonometric identities: one that is a nonzero
// number (the coin's ρ² = ρ²(sin²θ + cos²θ)) settles the question without a Gröbner basis.
bool some_minor_is_constant(const Prepared& p) {
  const unsigned n = static_cast<unsigned>(p.columns.size()), d = p.dimension;
  if (n < d || d == 0) return false;
  std::vector<unsigned> pick(d);
  for (unsigned i = 0; i < d; ++i) pick[i] = i;
  for (int tried = 0; tried < 24; ++tried) {
    GiNaC::matrix m(d, d);
    for (unsigned j = 0; j < d; ++j)
      for (unsigned i = 0; i < d; ++i) m(i, j) = p.columns[pick[j]][i];
    const ex minor = simplify(p.ring->to_spec(m.determinant()));
    if (GiNaC::is_a<GiNaC::numeric>(minor) && !minor.is_zero()) return true;
    int k = static_cast<int>(d) - 1;
    while (k >= 0 && pick[k] == n - d + static_cast<unsigned>(k)) --k;
    if (k < 0) break;
    ++pick[k];
    for (unsigned i = static_cast<unsigned>(k) + 1; i < d; ++i) pick[i] = pick[i - 1] + 1;
  }
  return false;
}

void prepare(const Model& model, const RankDropProblem& problem, Prepared& p) {
  p.ring = std::make_unique<TrigRing>(model, problem.shape);
  p.dimension = problem.dimension;
  p.result.label = problem.label;
  auto convert = [&](const std::vector<ex>& column, std::vector<ex>& scaled) {
    std::vector<TrigRing::Fraction> entries;
    ex denominator = 1;
    for (const auto& e : column) {
      std::string why;
      auto f = p.ring->to_ring(e, why);
      if (!f) {
        p.result.status = ZeroSetStatus::not_computed;
        p.result.reason = "an entry is not polynomial in the coordinates, sin and cos: " + why;
        return false;
      }
      denominator = GiNaC::lcm(denominator, f->denominator);
      entries.push_back(*f);
    }
    // Scaling a vector by its denominators' lcm keeps the span wherever the vector is defined.
    for (const auto& f : entries)
      scaled.push_back(GiNaC::expand(f.numerator * GiNaC::quo(denominator, f.denominator, GiNaC::symbol()).expand()));
    return true;
  };
  for (const auto& column : problem.columns) {
    std::vector<ex> scaled;
    if (!convert(column, scaled)) return;
    if (std::all_of(scaled.begin(), scaled.end(), [](const ex& e) { return e.is_zero(); })) continue;
    const bool duplicate = std::any_of(p.columns.begin(), p.columns.end(), [&](const std::vector<ex>& c) {
      for (std::size_t i = 0; i < c.size(); ++i)
        if (!c[i].is_equal(scaled[i])) return false;
      return true;
    });
    if (!duplicate) p.columns.push_back(scaled);
  }
  p.exclude_dimension = problem.exclude_dimension;
  for (const auto& column : problem.exclude_columns) {
    std::vector<ex> scaled;
    if (!convert(column, scaled)) return;
    p.exclude.push_back(scaled);
  }
  p.variables = p.ring->variables();
  p.result.status = ZeroSetStatus::computed;
  // Constant vectors spanning everything: some maximal minor is a nonzero number.
  GiNaC::matrix constant(p.dimension, 0);
  std::vector<std::vector<ex>> constants;
  for (const auto& c : p.columns)
    if (std::all_of(c.begin(), c.end(), [](const ex& e) { return GiNaC::is_a<GiNaC::numeric>(e); })) constants.push_back(c);
  if (constants.size() >= p.dimension) {
    GiNaC::matrix m(static_cast<unsigned>(constants.size()), p.dimension);
    for (unsigned j = 0; j < constants.size(); ++j)
      for (unsigned i = 0; i < p.dimension; ++i) m(j, i) = constants[j][i];
    if (m.rank() == p.dimension) {
      p.result.reason = "a maximal minor is a nonzero constant: the rank never drops";
      return;
    }
  }
  if (some_minor_is_constant(p)) {
    p.result.reason = "a maximal minor is a nonzero constant: the rank never drops";
    return;
  }
  if (p.columns.size() < p.dimension) {
    p.result.status = ZeroSetStatus::not_applicable;
    p.result.reason = "fewer independent vectors than the dimension: no full rank to lose";
    return;
  }
  const double minors = binomial(static_cast<unsigned>(p.columns.size()), p.dimension);
  if (minors > 1e6) {  // options.max_minors is applied by the caller
    p.result.status = ZeroSetStatus::not_computed;
    p.result.reason = fmt::format("{:.0f} maximal minors ({} vectors of length {}) exceed the limit", minors,
                                  p.columns.size(), p.dimension);
  }
}

std::string ring_for(const Prepared& p, int k) {
  std::string vars;
  for (const auto& v : p.variables) vars += (vars.empty() ? "" : ", ") + v.symbol.get_name();
  return fmt::format("ring R{0} = 0, ({1}), dp;\nshort = 0;\n", k, vars);
}

// Prints the minimal associated primes of I<k>, each with its dimension, reduced Gröbner basis,
// the normal form of every variable (constant when the component fixes it) and, for points, the
// univariate eliminant of every variable. Output lines are tagged with @@.
std::string components_of(const Prepared& p, int k) {
  std::string s = fmt::format("ideal G{0} = std(I{0});\nprint(\"@@P {0}\");\n", k);
  s += fmt::format("if (dim(G{0}) >= 0) {{\n  list L{0} = minAssGTZ(I{0});\n  ideal P{0}; int i{0}; poly e{0};\n", k);
  s += fmt::format("  for (i{0} = 1; i{0} <= size(L{0}); i{0}++) {{\n    P{0} = std(L{0}[i{0}]);\n", k);
  s += fmt::format("    print(\"@@C \" + string(dim(P{0})));\n", k);
  s += fmt::format("    int j{0}; for (j{0} = 1; j{0} <= size(P{0}); j{0}++) {{ print(\"@@G \" + string(P{0}[j{0}])); }}\n", k);
  for (std::size_t t = 0; t < p.variables.size(); ++t) {
    const std::string v = p.variables[t].symbol.get_name();
    std::string others = "1";
    for (std::size_t u = 0; u < p.variables.size(); ++u)
      if (u != t) others += "*" + p.variables[u].symbol.get_name();
    s += fmt::format("    print(\"@@V {1} \" + string(reduce({2}, P{0})));\n", k, t, v);
    s += fmt::format("    if (dim(P{0}) == 0) {{ e{0} = std(eliminate(P{0}, {2}))[1]; print(\"@@E {1} \" + string(e{0})); }}\n",
                     k, t, others);
  }
  s += fmt::format("    kill j{0};\n  }}\n}}\nprint(\"@@D {0}\");\n", k);
  return s;
}

// The Singular commands for one problem: the ideal of all maximal minors and S² + C² − 1.
std::string script_for(const Prepared& p, int k) {
  std::string entries;
  for (unsigned i = 0; i < p.dimension; ++i)
    for (const auto& c : p.columns) entries += (entries.empty() ? "" : ", ") + poly_text(c[i]);
  std::string relations;
  for (const auto& r : p.ring->circle_relations()) relations += ", " + poly_text(r);
  std::string s = ring_for(p, k);
  s += fmt::format("matrix A{0}[{1}][{2}] = {3};\n", k, p.dimension, p.columns.size(), entries);
  s += fmt::format("ideal I{0} = minor(A{0}, {1}){2};\n", k, p.dimension, relations);
  if (!p.exclude.empty()) {
    std::string excluded;
    for (unsigned i = 0; i < p.exclude_dimension; ++i)
      for (const auto& c : p.exclude) excluded += (excluded.empty() ? "" : ", ") + poly_text(c[i]);
    s += fmt::format("matrix B{0}[{1}][{2}] = {3};\nI{0} = sat(I{0}, minor(B{0}, {1}))[1];\n", k, p.exclude_dimension,
                     p.exclude.size(), excluded);
  }
  return s + components_of(p, k);
}

// A component whose real points are fewer than its complex dimension says (r1² + r2² = 0 is a
// complex curve pair with one real point): its real radical, decomposed again (realrad.lib).
std::string real_radical_script(const Prepared& p, int k, const std::vector<std::string>& generators) {
  std::string gens;
  for (const auto& g : generators) gens += (gens.empty() ? "" : ", ") + g;
  return ring_for(p, k) + fmt::format("ideal I{0} = realrad(ideal({1}));\n", k, gens) + components_of(p, k);
}

struct RawComponent {
  int dimension = 0;
  std::vector<std::string> generators;
  std::map<std::size_t, std::string> values, eliminants;
};

struct RawResult {
  bool done = false;
  std::vector<RawComponent> components;
};

std::map<int, RawResult> parse_output(const std::string& out) {
  std::map<int, RawResult> results;
  RawResult* current = nullptr;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("@@", 0) != 0) continue;
    const char tag = line.size() > 2 ? line[2] : ' ';
    const std::string rest = line.size() > 4 ? line.substr(4) : "";
    if (tag == 'P') {
      current = &results[std::stoi(rest)];
    } else if (!current) {
      continue;
    } else if (tag == 'C') {
      current->components.push_back({std::stoi(rest), {}, {}, {}});
    } else if (tag == 'G' && !current->components.empty()) {
      current->components.back().generators.push_back(rest);
    } else if ((tag == 'V' || tag == 'E') && !current->components.empty()) {
      const auto space = rest.find(' ');
      const std::size_t t = std::stoul(rest.substr(0, space));
      auto& target = tag == 'V' ? current->components.back().values : current->components.back().eliminants;
      target[t] = rest.substr(space + 1);
    } else if (tag == 'D') {
      current->done = true;
      current = nullptr;
    }
  }
  return results;
}

// ---- numeric side: points on a component and the rank there ----

using Point = std::vector<double>;  // values of the ring variables, in Prepared::variables order

double evaluate_at(const ex& e, const Prepared& p, const Point& z) {
  GiNaC::exmap at;
  for (std::size_t i = 0; i < p.variables.size(); ++i) at[p.variables[i].symbol] = z[i];
  const ex v = GiNaC::evalf(e.subs(at));
  return GiNaC::is_a<GiNaC::numeric>(v) ? GiNaC::ex_to<GiNaC::numeric>(v).to_double() : NAN;
}

// The d-th and the largest singular value of the spanning vectors at z.
std::pair<double, double> singular_values(const Prepared& p, const Point& z) {
  Eigen::MatrixXd a(p.dimension, p.columns.size());
  for (std::size_t j = 0; j < p.columns.size(); ++j)
    for (unsigned i = 0; i < p.dimension; ++i) a(i, j) = evaluate_at(p.columns[j][i], p, z);
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(a).singularValues();
  if (sv.size() == 0) return {0, 0};
  return {sv(sv.size() - 1), sv(0)};
}

// Rank below d at z: the d-th singular value vanishes, relative to the entries' size or absolutely
// (on a component where every entry vanishes, all singular values are rounding noise).
bool drops_at(const Prepared& p, const Point& z, double& ratio) {
  const auto [low, high] = singular_values(p, z);
  ratio = high > 0 ? low / high : 0;
  return low <= 1e-9 * std::max(1.0, high);
}

// Full rank at w: the d-th singular value clearly above rounding, relative to the largest.
bool full_at(const Prepared& p, const Point& w, double& ratio) {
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

double angle_of(const Prepared& p, const Point& z, std::size_t sine_index) {
  const unsigned angle = p.variables[sine_index].angle;
  for (std::size_t j = 0; j < p.variables.size(); ++j)
    if (p.variables[j].kind == RingVariable::Kind::cosine && p.variables[j].angle == angle)
      return std::atan2(z[sine_index], z[j]);
  return 0;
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
      if (std::abs(v - sgn * pi / k) < 1e-12) return fmt::format("{}pi{}", sgn < 0 ? "-" : "", k > 1 ? "/" + std::to_string(k) : "");
  if (std::abs(std::abs(v) - 2 * pi / 3) < 1e-12) return v < 0 ? "-2*pi/3" : "2*pi/3";
  if (std::abs(std::abs(v) - 3 * pi / 4) < 1e-12) return v < 0 ? "-3*pi/4" : "3*pi/4";
  if (std::abs(std::abs(v) - 5 * pi / 6) < 1e-12) return v < 0 ? "-5*pi/6" : "5*pi/6";
  return fmt::format("{:.6g}", v);
}

std::string point_text(const Prepared& p, const Point& z) {
  std::string out;
  for (std::size_t j = 0; j < p.variables.size(); ++j) {
    const auto& v = p.variables[j];
    if (v.kind == RingVariable::Kind::cosine) continue;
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
    out.push_back(z);
  }
  return out;
}

// Off the component but close to z: each coordinate (each angle) moved by about `scale`.
Point nearby(const Prepared& p, const Point& z, int variant, double scale) {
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
        if (p.variables[i].kind == RingVariable::Kind::cosine && p.variables[i].angle == v.angle) w[i] = std::cos(theta);
    }
  }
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
  for (int k = 0; k < d; ++k) companion(0, k) = -c[static_cast<std::size_t>(d - 1 - k)] / c[static_cast<std::size_t>(d)];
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

ex parse(const std::string& text, const GiNaC::symtab& table) {
  GiNaC::parser reader(table, true);
  return reader(text);
}

// Everything about one component, from Singular's raw lines.
// Smooth point of a component of dimension d: the generators' Jacobian has rank n − d there, so
// (implicit functions) the real points near it form a d-dimensional piece.
bool smooth_point(const Prepared& p, const std::vector<ex>& generators, const Point& z, int dimension) {
  const std::size_t n = p.variables.size();
  Eigen::MatrixXd J(generators.size(), n);
  for (std::size_t i = 0; i < generators.size(); ++i)
    for (std::size_t j = 0; j < n; ++j) J(i, j) = evaluate_at(generators[i].diff(p.variables[j].symbol), p, z);
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues();
  long rank = 0;
  for (long i = 0; i < sv.size(); ++i) rank += sv(i) > 1e-5 * std::max(1.0, sv(0));  // Newton stops near a singular point with a Jacobian of ~√residual
  return rank == static_cast<long>(n) - dimension;
}

// `real_radical`: set when the component's real dimension may be below its complex one (no real
// point found, or only singular ones); the caller then decomposes its real radical instead.
std::optional<ZeroSetComponent> finish_component(const Prepared& p, const RawComponent& raw, std::string& note,
                                                 bool* real_radical = nullptr) {
  const GiNaC::symtab table = p.ring->symbol_table();
  std::vector<ex> generators;
  for (const auto& g : raw.generators) generators.push_back(parse(g, table));
  const std::size_t n = p.variables.size();
  std::vector<std::optional<GiNaC::numeric>> value(n);
  for (const auto& [t, text] : raw.values) {
    const ex v = parse(text, table);
    if (GiNaC::is_a<GiNaC::numeric>(v)) value[t] = GiNaC::ex_to<GiNaC::numeric>(v);
  }
  ZeroSetComponent c;
  c.dimension = raw.dimension;
  const auto relations = p.ring->circle_relations();
  auto is_relation = [&](const ex& g) {
    return std::any_of(relations.begin(), relations.end(), [&](const ex& r) { return (g - r).expand().is_zero(); });
  };

  // Real points: sound exclusion first, then numeric location.
  std::map<ex, Interval, GiNaC::ex_is_less> everywhere, bounds;
  for (const auto& v : p.variables) {
    const double inf = std::numeric_limits<double>::infinity();
    const Interval all = v.kind == RingVariable::Kind::plain ? Interval{-inf, inf} : Interval{-1, 1};
    everywhere[v.symbol] = all;
    bounds[v.symbol] = v.kind == RingVariable::Kind::plain && v.bounded ? Interval{v.lower, v.upper} : all;
  }
  std::vector<Point> points;
  bool no_real_point = false, none_in_bounds = false;
  for (const auto& g : generators) {
    no_real_point |= !interval_of(g, everywhere).contains_zero();
    none_in_bounds |= !interval_of(g, bounds).contains_zero();
  }
  std::vector<ex> system = generators;
  if (raw.dimension == 0 && !no_real_point) {
    std::vector<std::vector<double>> roots(n);
    for (const auto& [t, text] : raw.eliminants) {
      const ex e = parse(text, table);
      if (real_root_count(e, p.variables[t].symbol) == 0) no_real_point = true;  // Sturm: exact
      roots[t] = real_roots(e, p.variables[t].symbol);
    }
    if (!no_real_point) {
      std::vector<Point> candidates{Point(n)};
      for (std::size_t t = 0; t < n; ++t) {
        std::vector<Point> next;
        for (const auto& z : candidates)
          for (double r : roots[t]) {
            Point w = z;
            w[t] = r;
            next.push_back(w);
          }
        candidates = std::move(next);
        if (candidates.size() > 4096) break;
      }
      for (const auto& z : candidates) {
        double residual = 0;
        for (const auto& g : generators) residual = std::max(residual, std::abs(evaluate_at(g, p, z)));
        if (residual < 1e-8)
          if (auto polished = newton_onto(p, system, z)) points.push_back(*polished);
      }
    }
  }
  if (no_real_point) {
    note += fmt::format("{}a component of dimension {} without real points was left out", note.empty() ? "" : "; ",
                        raw.dimension);
    return std::nullopt;
  }
  if (raw.dimension > 0) {
    for (const auto& z0 : starts(p, 24))
      if (auto z = newton_onto(p, system, z0)) {
        points.push_back(*z);
        if (inside_bounds(p, *z)) break;
      }
    if (real_radical)
      *real_radical = std::none_of(points.begin(), points.end(), [&](const Point& z) {
        return smooth_point(p, generators, z, raw.dimension);
      });
  }

  // Equations in the spec's names: fixed coordinates as values, the rest as generators.
  std::vector<bool> fixed(n, false);
  for (std::size_t j = 0; j < n; ++j) {
    const auto& v = p.variables[j];
    if (v.kind == RingVariable::Kind::plain && value[j]) {
      c.equations.push_back(fmt::format("{} = {}", v.name, to_text(*value[j])));
      fixed[j] = true;
    } else if (v.kind == RingVariable::Kind::sine && value[j]) {
      for (std::size_t i = 0; i < n; ++i)
        if (p.variables[i].kind == RingVariable::Kind::cosine && p.variables[i].angle == v.angle && value[i]) {
          const double theta = std::atan2(value[j]->to_double(), value[i]->to_double());
          c.equations.push_back(fmt::format("{} = {}", v.name, number_text(theta)));
          fixed[j] = fixed[i] = true;
        }
    }
  }
  for (const auto& g : generators) {
    c.ideal.push_back(p.ring->to_spec(g));
    bool only_fixed = true;
    for (std::size_t j = 0; j < n; ++j) only_fixed &= fixed[j] || !g.has(p.variables[j].symbol);
    if (only_fixed || is_relation(g)) continue;
    c.equations.push_back(to_text(p.ring->to_spec(g)) + " = 0");
  }
  if (raw.dimension == 0)
    for (const auto& z : points) c.real_points.push_back(point_text(p, z) + (inside_bounds(p, z) ? "" : " (outside the bounds)"));
  const bool some_inside = std::any_of(points.begin(), points.end(), [&](const Point& z) { return inside_bounds(p, z); });
  c.in_bounds = some_inside ? "yes" : (none_in_bounds || (raw.dimension == 0 && !points.empty()) ? "no" : "not decided");
  if (points.empty()) {
    c.check = "not confirmed: no real point on it was located numerically (its absence is not proved, so it is kept)";
  } else {
    const Point& z = some_inside ? *std::find_if(points.begin(), points.end(), [&](const Point& q) { return inside_bounds(p, q); })
                                 : points.front();
    c.check = confirm(p, generators, z, c.confirmed);
  }
  return c;
}

}  // namespace

bool rank_never_drops(const Model& model, const RankDropProblem& problem) {
  Prepared p;
  prepare(model, problem, p);
  return p.result.status == ZeroSetStatus::computed && !p.result.reason.empty();
}

const char* status_text(ZeroSetStatus s) {
  switch (s) {
    case ZeroSetStatus::computed: return "computed";
    case ZeroSetStatus::not_computed: return "not computed";
    case ZeroSetStatus::not_applicable: return "not applicable";
  }
  return "";
}

std::vector<ZeroSet> rank_drop_sets(const Model& model, const std::vector<RankDropProblem>& problems,
                                    const ZeroSetOptions& options) {
  std::vector<Prepared> prepared(problems.size());
  std::string script = "option(redSB);\nLIB \"primdec.lib\";\nLIB \"elim.lib\";\n";
  std::map<std::string, int> seen;  // identical problems (stacked agents) are computed once
  int count = 0;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    Prepared& p = prepared[i];
    prepare(model, problems[i], p);
    if (p.result.status != ZeroSetStatus::computed || !p.result.reason.empty()) continue;
    if (binomial(static_cast<unsigned>(p.columns.size()), p.dimension) > options.max_minors) {
      p.result.status = ZeroSetStatus::not_computed;
      p.result.reason = fmt::format("more than {} maximal minors", options.max_minors);
      continue;
    }
    const std::string body = script_for(p, 0);
    if (const auto it = seen.find(body); it != seen.end()) {
      p.batch_index = it->second;
      continue;
    }
    p.batch_index = count++;
    seen[body] = p.batch_index;
    script += script_for(p, p.batch_index);
  }
  script += "quit;\n";

  std::map<int, RawResult> raw;
  std::string failure;
  if (count > 0) {
    const SubprocessResult run =
        run_subprocess({"Singular", "-q", "--no-rc", "--no-warn", "-t"}, script, {options.seconds, 4096});
    if (!run.started)
      failure = "Singular could not be run (" + run.error + "; scripts/install-deps.sh installs it)";
    else if (run.timed_out)
      failure = fmt::format("Singular did not finish within {:.0f} s", options.seconds);
    else if (run.exit_code != 0)
      failure = "Singular failed (" + (run.error.empty() ? "exit " + std::to_string(run.exit_code) : run.error) + ")";
    raw = parse_output(run.output);
  }
  struct Doubtful {
    std::size_t problem, position;  // component at `position` of prepared[problem].result
    int batch;                      // index of its real-radical computation
  };
  std::vector<Doubtful> doubtful;
  std::map<std::string, int> radical_seen;
  std::string radical_script = "option(redSB);\nLIB \"primdec.lib\";\nLIB \"realrad.lib\";\n";
  for (std::size_t i = 0; i < prepared.size(); ++i) {
    Prepared& p = prepared[i];
    if (p.batch_index < 0) continue;
    const auto it = raw.find(p.batch_index);
    if (it == raw.end() || !it->second.done) {
      p.result.status = ZeroSetStatus::not_computed;
      p.result.reason = failure.empty() ? "Singular's output for this set is incomplete" : failure;
      continue;
    }
    std::string note;
    for (const auto& component : it->second.components) {
      bool real_radical = false;
      auto c = finish_component(p, component, note, &real_radical);
      if (!c) continue;
      if (real_radical) {
        const std::string body = real_radical_script(p, 0, component.generators);
        auto [at, fresh] = radical_seen.try_emplace(body, static_cast<int>(radical_seen.size()));
        if (fresh) radical_script += real_radical_script(p, 100000 + at->second, component.generators);
        doubtful.push_back({i, p.result.components.size(), at->second});
      }
      p.result.components.push_back(*c);
    }
    p.result.reason = note;
  }
  if (!doubtful.empty()) {
    const SubprocessResult run = run_subprocess({"Singular", "-q", "--no-rc", "--no-warn", "-t"},
                                                radical_script + "quit;\n", {options.seconds, 4096});
    const std::map<int, RawResult> radical = parse_output(run.output);
    // Replace from the back, so that earlier positions stay valid.
    for (auto d = doubtful.rbegin(); d != doubtful.rend(); ++d) {
      Prepared& p = prepared[d->problem];
      auto& components = p.result.components;
      const auto it = radical.find(100000 + d->batch);
      if (it == radical.end() || !it->second.done) {
        components[d->position].check += "; its real dimension may be lower (the real radical did not finish)";
        continue;
      }
      std::vector<ZeroSetComponent> real;
      std::string note;
      for (const auto& component : it->second.components)
        if (auto c = finish_component(p, component, note)) real.push_back(*c);
      if (real.empty()) note = "a component without real points (its real radical is 1) was left out";
      if (!note.empty()) p.result.reason += (p.result.reason.empty() ? "" : "; ") + note;
      components.erase(components.begin() + static_cast<long>(d->position));
      components.insert(components.begin() + static_cast<long>(d->position), real.begin(), real.end());
    }
  }
  std::vector<ZeroSet> out;
  for (auto& p : prepared) out.push_back(std::move(p.result));
  return out;
}

}  // namespace pcdgen
