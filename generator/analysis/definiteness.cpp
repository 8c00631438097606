#include "analysis/definiteness.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <stdexcept>

#include "analysis/trig_polynomial.hpp"
#include "symbolic/simplify.hpp"
#include "symbolic/text.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::matrix;
using GiNaC::numeric;
using IntervalMatrix = std::vector<std::vector<Interval>>;  // lower triangle: a[i][j], j ≤ i
using Box = std::vector<Interval>;

constexpr double kInf = std::numeric_limits<double>::infinity();

// One entry, its natural enclosure and, for the mean-value form f(m) + Σ ∂f/∂x_j(box)(x_j − m_j)
// (tighter on small boxes, where the natural one overestimates by the box's width), its
// derivatives. The two enclosures are intersected: both contain every value.
struct EntryEnclosure {
  bool zero = false;
  std::optional<IntervalExpression> value;
  std::vector<std::optional<IntervalExpression>> derivative;  // per coordinate; empty: no mean-value form

  std::optional<Interval> operator()(const Box& box, const Box& mid, bool finite) const {
    if (zero) return Interval{0, 0};
    auto natural = (*value)(box);
    if (!natural || !finite || derivative.empty()) return natural;
    std::optional<Interval> at_mid = (*value)(mid);
    if (!at_mid) return natural;
    Interval mv = *at_mid;
    for (std::size_t j = 0; j < derivative.size(); ++j) {
      if (!derivative[j]) continue;
      const auto d = (*derivative[j])(box);
      if (!d) return natural;
      mv = interval_add(mv, interval_mul(*d, interval_sub(box[j], mid[j])));
    }
    return Interval{std::max(natural->lo, mv.lo), std::min(natural->hi, mv.hi)};
  }
};

class MatrixEnclosure {
 public:
  // Throws std::invalid_argument when an entry cannot be enclosed (another symbol, a function).
  MatrixEnclosure(const matrix& A, const ShapeDomain& domain, const IntervalBox& parameters) : n_(A.rows()) {
    for (unsigned i = 0; i < n_; ++i)
      for (unsigned j = 0; j <= i; ++j) {
        EntryEnclosure e;
        const ex& a = A(i, j);
        e.zero = a.is_zero();
        if (!e.zero) {
          e.value.emplace(a, domain.symbols, parameters);
          bool depends = false;
          for (const ex& x : domain.symbols) depends |= a.has(x);
          if (depends)
            for (const ex& x : domain.symbols)
              e.derivative.push_back(
                  a.has(x) ? std::optional<IntervalExpression>(std::in_place, a.diff(GiNaC::ex_to<GiNaC::symbol>(x)),
                                                               domain.symbols, parameters)
                           : std::nullopt);
        }
        entries_.push_back(std::move(e));
      }
  }

  std::optional<IntervalMatrix> operator()(const Box& box) const {
    bool finite = true;
    Box mid(box.size());
    for (std::size_t j = 0; j < box.size(); ++j) {
      finite &= std::isfinite(box[j].lo) && std::isfinite(box[j].hi);
      mid[j] = interval_point(0.5 * box[j].lo + 0.5 * box[j].hi);  // any point of the box will do
    }
    IntervalMatrix a(n_);
    std::size_t k = 0;
    for (unsigned i = 0; i < n_; ++i)
      for (unsigned j = 0; j <= i; ++j) {
        const auto v = entries_[k++](box, mid, finite);
        if (!v) return std::nullopt;
        a[i].push_back(*v);
      }
    return a;
  }

 private:
  unsigned n_;
  std::vector<EntryEnclosure> entries_;
};

// Interval LDLᵀ: w_ik = a_ik − Σ_{j<k} w_ij w_kj / d_j, d_k = a_kk − Σ_{j<k} w_kj² / d_j. Returns
// the index of the first pivot whose lower bound is not positive (n when all are), and that bound.
std::pair<unsigned, double> first_nonpositive_pivot(IntervalMatrix a) {
  const unsigned n = static_cast<unsigned>(a.size());
  std::vector<Interval> d(n);
  for (unsigned k = 0; k < n; ++k) {
    Interval pivot = a[k][k];
    for (unsigned j = 0; j < k; ++j) pivot = interval_sub(pivot, *interval_div(interval_sqr(a[k][j]), d[j]));
    if (!(pivot.lo > 0)) return {k, pivot.lo};
    d[k] = pivot;
    for (unsigned i = k + 1; i < n; ++i) {
      Interval w = a[i][k];
      for (unsigned j = 0; j < k; ++j) w = interval_sub(w, *interval_div(interval_mul(a[i][j], a[k][j]), d[j]));
      a[i][k] = w;
    }
  }
  return {n, kInf};
}

numeric decimal_of(double v) { return decimal_rational(v); }

// The simplest rational (smallest denominator) in [p, q]: 0 if the interval holds it, and so on;
// a witness point reads as l = 0 or l = 1/2 rather than l = 0.30000000000000004.
numeric simplest_rational(numeric p, numeric q, int depth = 0) {
  if (p <= 0 && q >= 0) return 0;
  if (q < 0) return -simplest_rational(-q, -p, depth);
  const numeric floor = GiNaC::iquo(p.numer(), p.denom());
  if (floor == p) return p;
  if (floor + 1 <= q || depth > 40) return floor + 1 <= q ? floor + 1 : p;
  return floor + 1 / simplest_rational(1 / (q - floor), 1 / (p - floor), depth + 1);
}

struct ExactPoint {
  GiNaC::exmap trig, plain;
  std::string described;
};

// A rational point in the middle half of the box; angles on rational points of the unit circle
// (cos = (1 − u²)/(1 + u²), sin = 2u/(1 + u²), θ = 2 atan u), which must lie inside the box.
std::optional<ExactPoint> point_in(const ShapeDomain& domain, const Box& box) {
  ExactPoint p;
  for (std::size_t j = 0; j < box.size(); ++j) {
    double lo = box[j].lo, hi = box[j].hi;
    if (!domain.finite[j]) lo = -1, hi = 1;  // an unbounded coordinate: any value lies in its domain
    const double quarter = (hi - lo) / 4;
    if (!domain.angle[j]) {
      const numeric v = simplest_rational(decimal_of(lo + quarter), decimal_of(hi - quarter));
      p.plain[domain.symbols[j]] = v;
      p.described += fmt::format("{}{} = {}", p.described.empty() ? "" : "; ", domain.names[j], to_text(v));
      continue;
    }
    const double a = std::max(lo + quarter, -3.1), b = std::min(hi - quarter, 3.1);
    if (!(a <= b)) return std::nullopt;
    const numeric u = simplest_rational(decimal_of(std::tan(a / 2)), decimal_of(std::tan(b / 2)));
    const double theta = 2 * std::atan(u.to_double());
    if (!(theta > lo + 1e-9 && theta < hi - 1e-9)) return std::nullopt;
    const numeric c = (1 - u * u) / (1 + u * u), s = 2 * u / (1 + u * u);
    p.trig[GiNaC::cos(domain.symbols[j])] = c;
    p.trig[GiNaC::sin(domain.symbols[j])] = s;
    p.plain[domain.symbols[j]] = 2 * GiNaC::atan(u);
    p.described += fmt::format("{}{}: (cos, sin) = ({}, {})", p.described.empty() ? "" : "; ", domain.names[j],
                               to_text(c), to_text(s));
  }
  return p;
}

// The exact LDLᵀ pivots of A at the point, in order, up to the first that is ≤ 0; nullopt when an
// entry is not a rational number there (a pole, a square root, an angle outside sin/cos).
std::optional<std::vector<numeric>> exact_pivots(const std::vector<std::vector<ex>>& lower, const ExactPoint& p,
                                                 const GiNaC::exmap& parameters) {
  const std::size_t n = lower.size();
  std::vector<std::vector<numeric>> a(n);
  try {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j <= i; ++j) {
        const ex v = GiNaC::normal(lower[i][j]
                                       .subs(p.trig, GiNaC::subs_options::no_pattern)
                                       .subs(p.plain, GiNaC::subs_options::no_pattern)
                                       .subs(parameters, GiNaC::subs_options::no_pattern));
        if (!GiNaC::is_a<numeric>(v) || !GiNaC::ex_to<numeric>(v).is_rational()) return std::nullopt;
        a[i].push_back(GiNaC::ex_to<numeric>(v));
      }
  } catch (const std::exception&) {
    return std::nullopt;
  }
  std::vector<numeric> d;
  for (std::size_t k = 0; k < n; ++k) {
    numeric pivot = a[k][k];
    for (std::size_t j = 0; j < k; ++j) pivot -= a[k][j] * a[k][j] / d[j];
    d.push_back(pivot);
    if (pivot <= 0) break;
    for (std::size_t i = k + 1; i < n; ++i)
      for (std::size_t j = 0; j < k; ++j) a[i][k] -= a[i][j] * a[k][j] / d[j];
  }
  return d;
}

std::string box_text(const ShapeDomain& domain, const Box& box) {
  std::string out;
  for (std::size_t j = 0; j < box.size(); ++j)
    out += fmt::format("{}{} ∈ [{:.6g}, {:.6g}]", j ? ", " : "", domain.names[j], box[j].lo, box[j].hi);
  return out.empty() ? "the single point (no shape coordinate)" : out;
}

// The subdivision: boxes are taken first in, first out (the budget spreads over the domain), each
// proved by `positive` or split at the midpoint of its widest finite coordinate. `on_failure` is
// called on a box that was not proved; it returns true to stop (a witness was found).
struct Search {
  unsigned boxes = 0;
  std::vector<Box> unresolved;
  double least_bound = kInf;
  bool stopped = false;
};

Search subdivide(const ShapeDomain& domain, unsigned max_boxes,
                 const std::function<std::optional<double>(const Box&)>& failed_bound,
                 const std::function<bool(const Box&)>& on_failure) {
  Search s;
  std::deque<Box> queue{domain.range};
  while (!queue.empty()) {
    if (s.boxes >= max_boxes) {
      s.unresolved.insert(s.unresolved.end(), queue.begin(), queue.end());
      break;
    }
    const Box box = queue.front();
    queue.pop_front();
    ++s.boxes;
    const std::optional<double> bound = failed_bound(box);  // nullopt: proved on the box
    if (!bound) continue;
    s.least_bound = std::min(s.least_bound, *bound);
    if (on_failure(box)) {
      s.stopped = true;
      return s;
    }
    int widest = -1;
    double width = 0;
    for (std::size_t j = 0; j < box.size(); ++j) {
      const double w = box[j].width();
      const double scale = std::max(1.0, std::max(std::fabs(box[j].lo), std::fabs(box[j].hi)));
      if (domain.finite[j] && w > 1e-9 * scale && w / scale > width) widest = static_cast<int>(j), width = w / scale;
    }
    if (widest < 0) {
      s.unresolved.push_back(box);
      continue;
    }
    Box left = box, right = box;
    const double m = 0.5 * box[widest].lo + 0.5 * box[widest].hi;
    left[widest].hi = m, right[widest].lo = m;
    queue.push_back(left), queue.push_back(right);
  }
  return s;
}

std::vector<std::vector<ex>> lower_triangle(const matrix& A) {
  std::vector<std::vector<ex>> out(A.rows());
  for (unsigned i = 0; i < A.rows(); ++i)
    for (unsigned j = 0; j <= i; ++j) out[i].push_back(expand_trig(A(i, j)));
  return out;
}

}  // namespace

std::string ShapeDomain::text() const {
  std::string out;
  for (std::size_t j = 0; j < symbols.size(); ++j) {
    std::string range_text = !finite[j] ? "(−∞, ∞) (unbounded)"
                             : angle[j] && range[j].lo == -interval_pi().hi && range[j].hi == interval_pi().hi
                                 ? "[−π, π] (unbounded, 2π-periodic)"
                                 : fmt::format("[{:.6g}, {:.6g}]", range[j].lo, range[j].hi);
    out += fmt::format("{}{} ∈ {}", j ? "; " : "", names[j], range_text);
  }
  return out;
}

ParameterValues::ParameterValues(const Model& model) {
  auto around = [](double v) { return Interval{std::nextafter(v, -kInf), std::nextafter(v, kInf)}; };
  for (const auto& p : model.parameters)
    intervals[p.name.symbol] = around(p.value), exact[p.name.symbol] = decimal_rational(p.value);
  for (const auto& g : model.control.gains)
    intervals[g.name.symbol] = around(g.value), exact[g.name.symbol] = decimal_rational(g.value);
}

ShapeDomain shape_domain(const Model& model, const std::vector<unsigned>& shape, const std::vector<ex>& entries,
                         const std::vector<std::vector<double>>& include) {
  ShapeDomain d;
  PointSymbols used;  // which coordinates are arguments of sin/cos (witness points on the unit circle)
  for (const ex& e : entries) used.collect(expand_trig(e));
  for (std::size_t k = 0; k < shape.size(); ++k) {
    const unsigned i = shape[k];
    const ex x = model.r[i].symbol;
    if (std::none_of(entries.begin(), entries.end(), [&](const ex& e) { return e.has(x); })) continue;
    const bool angle = used.angles.count(x) > 0;
    d.symbols.push_back(x);
    d.names.push_back(model.r[i].name);
    d.angle.push_back(angle);
    if (model.r_bounded[i]) {
      // One ulp outward: a bound written as pi is the double below π, and the claim is about π.
      Interval r{std::nextafter(model.r_bounds[i].first, -kInf), std::nextafter(model.r_bounds[i].second, kInf)};
      for (const auto& c : include)
        if (k < c.size() && std::isfinite(c[k])) r.lo = std::min(r.lo, c[k]), r.hi = std::max(r.hi, c[k]);
      d.range.push_back(r), d.finite.push_back(true);
    } else if (std::all_of(entries.begin(), entries.end(), [&](const ex& e) { return periodic_in(e, x); })) {
      d.range.push_back({-interval_pi().hi, interval_pi().hi}), d.finite.push_back(true);
    } else {
      d.range.push_back({-kInf, kInf}), d.finite.push_back(false);
    }
  }
  return d;
}

Definiteness positive_definite_on_bounds(const Model& model, const std::vector<unsigned>& shape, const matrix& A,
                                         const std::string& name, const DefinitenessOptions& options,
                                         const ParameterValues* values) {
  Definiteness out;
  std::optional<ParameterValues> own;
  if (!values) values = &own.emplace(model);
  std::vector<ex> entries;
  for (unsigned i = 0; i < A.rows(); ++i)
    for (unsigned j = 0; j <= i; ++j) entries.push_back(A(i, j));
  if (A.rows() == 0) {
    out.verdict = Definite::proved;
    out.method = "empty matrix";
    return out;
  }
  const ShapeDomain domain = shape_domain(model, shape, entries);
  std::optional<MatrixEnclosure> enclose;
  try {
    enclose.emplace(A, domain, values->intervals);
  } catch (const std::invalid_argument& e) {
    out.method = "interval LDLᵀ over the bounds: not attempted";
    out.undecided = fmt::format("{} has an entry interval arithmetic cannot enclose ({})", name, e.what());
    return out;
  }
  const auto lower = lower_triangle(A);
  const GiNaC::exmap& parameters = values->exact;
  unsigned points = 0;
  std::optional<double> least_pivot;
  std::string least_at;
  const Search s = subdivide(
      domain, options.max_boxes,
      [&](const Box& box) -> std::optional<double> {
        const auto a = (*enclose)(box);
        if (!a) return -kInf;  // an entry is not bounded on the box (a possible pole)
        const auto [k, bound] = first_nonpositive_pivot(*a);
        if (k == A.rows()) return std::nullopt;
        return bound;
      },
      [&](const Box& box) {
        if (points >= options.max_points) return false;
        const auto p = point_in(domain, box);
        if (!p) return false;
        ++points;
        const auto d = exact_pivots(lower, *p, parameters);
        if (!d) return false;
        const numeric last = d->back();
        if (!least_pivot || last.to_double() < *least_pivot)
          least_pivot = last.to_double(), least_at = p->described.empty() ? "any point" : p->described;
        if (last > 0) return false;
        numeric minor = 1;
        for (const numeric& v : *d) minor *= v;
        Witness w;
        w.entry = fmt::format("leading principal minor {} of {}", d->size(), name);
        w.point = p->described.empty() ? "any point (the matrix is constant)" : p->described;
        w.value = to_text(minor);
        w.exact = true;
        w.substitution = {p->trig, p->plain, parameters};
        out.witness = w;
        return true;
      });
  out.boxes = s.boxes;
  const std::string where = domain.symbols.empty() ? "the constant matrix" : domain.text();
  if (out.witness) {
    out.verdict = Definite::refuted;
    out.method =
        fmt::format("a leading principal minor ≤ 0 at a rational point inside the bounds ({}), exactly", where);
  } else if (s.unresolved.empty()) {
    out.verdict = Definite::proved;
    out.method = domain.symbols.empty()
                     ? std::string("LDLᵀ pivots > 0 by outward-rounded interval arithmetic (a constant matrix)")
                     : fmt::format("LDLᵀ pivots > 0 by outward-rounded interval arithmetic on {} box{} over {}",
                                   s.boxes, s.boxes == 1 ? "" : "es", where);
  } else {
    out.method = fmt::format("interval LDLᵀ on {} boxes over {}: not decided", s.boxes, where);
    std::string unbounded;
    for (std::size_t j = 0; j < domain.symbols.size(); ++j)
      if (!domain.finite[j]) unbounded += (unbounded.empty() ? "" : ", ") + domain.names[j];
    out.undecided =
        fmt::format("{} boxes over {} left unresolved by interval arithmetic after {} evaluated, e.g. {}{}",
                    s.unresolved.size(), where, s.boxes, box_text(domain, s.unresolved.front()),
                    unbounded.empty() ? "" : " (" + unbounded + " unbounded and not an angle: give bounds)");
    out.evidence = fmt::format("least pivot lower bound on them {:.4g}", s.least_bound);
    if (least_pivot)
      out.evidence += fmt::format("; least pivot at the {} rational point{} tried {:.6g} at {}", points,
                                  points == 1 ? "" : "s", *least_pivot, least_at);
  }
  return out;
}

EigenvalueBound largest_eigenvalue_bound(const Model& model, const std::vector<unsigned>& shape, const matrix& A,
                                         const matrix& B, double start, const std::vector<std::vector<double>>& include,
                                         const ParameterValues* values) {
  EigenvalueBound out;
  std::optional<ParameterValues> own;
  if (!values) values = &own.emplace(model);
  if (A.rows() == 0) return out;
  std::vector<ex> entries;
  for (unsigned i = 0; i < A.rows(); ++i)
    for (unsigned j = 0; j <= i; ++j) entries.push_back(A(i, j)), entries.push_back(B(i, j));
  const ShapeDomain domain = shape_domain(model, shape, entries, include);
  // t·B − A as one expression per entry, t a variable held at a point: its mean-value form is
  // tight where the bound is decided (λ = t at a maximum of λ, where the derivative vanishes);
  // t·[B] − [A] from separate enclosures would lose the box's width there.
  static const GiNaC::symbol tau("t_eigenvalue_bound");
  matrix C(A.rows(), A.cols());
  for (unsigned i = 0; i < A.rows(); ++i)
    for (unsigned j = 0; j <= i; ++j) C(i, j) = tau * B(i, j) - A(i, j);
  ShapeDomain with_t = domain;
  with_t.symbols.push_back(tau), with_t.names.push_back("t"), with_t.range.push_back({0, 0});
  with_t.angle.push_back(false), with_t.finite.push_back(true);
  std::optional<MatrixEnclosure> enclose;
  try {
    enclose.emplace(C, with_t, values->intervals);
  } catch (const std::invalid_argument& e) {
    out.method = fmt::format("not certified: an entry interval arithmetic cannot enclose ({})", e.what());
    return out;
  }
  const double base = start > 0 ? start : 1e-300;
  // Rungs above the sampled value: tight first (a constant matrix is proved at 1 + 2⁻⁴⁰), looser
  // when the sample missed the maximum or the enclosures need more margin than the budget gives.
  const double rungs[] = {0x1p-40, 0x1p-20, 0x1p-12, 0x1p-9, 0x1p-6, 0x1p-4, 0.25, 1, 3, 15};
  unsigned total = 0;
  for (const double rung : rungs) {
    const double t = base * (1 + rung);
    const Search s = subdivide(
        domain, 512,
        [&](const Box& box) -> std::optional<double> {
          Box at = box;
          at.push_back(interval_point(t));
          const auto m = (*enclose)(at);
          if (!m) return -kInf;
          const auto [k, bound] = first_nonpositive_pivot(*m);
          if (k == m->size()) return std::nullopt;
          return bound;
        },
        [](const Box&) { return false; });
    total += s.boxes;
    if (s.unresolved.empty()) {
      out.certified = true, out.value = t;
      out.method = fmt::format(
          "t·B − A proved positive definite (interval LDLᵀ) on {} box{} over {}, t = {:.6g} = "
          "(1 + {:.3g}) × the sampled maximum",
          s.boxes, s.boxes == 1 ? "" : "es", domain.symbols.empty() ? "the constant matrices" : domain.text(), t, rung);
      return out;
    }
  }
  out.method = fmt::format(
      "not certified: t·B − A not proved positive definite for t up to 16 × the sampled maximum "
      "({} boxes over {})",
      total, domain.text());
  return out;
}

}  // namespace pcdgen
