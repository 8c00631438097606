#include "analysis/numeric.hpp"

#include <fmt/format.h>

#include <cmath>
#include <new>
#include <stdexcept>
#include <vector>

#include "symbolic/canonical_order.hpp"

namespace pcdgen {

Sampler::Sampler(const Model& model, unsigned seed)
    : model_(model), rng_(seed), parameters_(model.parameter_values()) {}

SamplePoint Sampler::next() {
  SamplePoint p;
  p.values = parameters_;
  std::uniform_real_distribution<double> unit(-1.0, 1.0), fraction(0.05, 0.95);
  // Rationals with a modest denominator keep numeric evaluation well conditioned and exact-ish.
  auto rational = [](double v) { return GiNaC::numeric(static_cast<long>(std::lround(v * 4096))) / 4096; };
  for (const auto& c : model_.s) p.values[c.symbol] = rational(2 * unit(rng_));
  for (unsigned i = 0; i < model_.nr(); ++i) {
    const auto [lo, hi] = model_.r_bounds[i];
    const double v = lo + (hi - lo) * fraction(rng_);
    p.r.push_back(v);
    p.values[model_.r[i].symbol] = rational(v);
  }
  for (const auto* group : {&model_.ds, &model_.dr, &model_.inputs})
    for (const auto& c : *group) p.values[c.symbol] = rational(unit(rng_));
  p.values[model_.time] = rational(fraction(rng_) * 10);
  return p;
}

std::string SamplePoint::describe_r(const Model& model) const {
  std::string out;
  for (unsigned i = 0; i < r.size() && i < 6; ++i)
    out += fmt::format("{}{} = {:.4g}", out.empty() ? "" : ", ", model.r[i].name, r[i]);
  if (r.size() > 6) out += ", ...";
  return out;
}

double evaluate(const GiNaC::ex& e, const GiNaC::exmap& at) {
  const GiNaC::ex v = canonical_evalf(e, at);  // canonical order: the same last bits in every run
  if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real())
    throw std::runtime_error(fmt::format("expression does not evaluate to a real number: {}", canonical_text(e)));
  const double d = GiNaC::ex_to<GiNaC::numeric>(v).to_double();
  if (!std::isfinite(d)) throw std::runtime_error("expression is not finite at the sample point");
  return d;
}

Eigen::MatrixXd evaluate(const GiNaC::matrix& m, const GiNaC::exmap& at) {
  Eigen::MatrixXd out(m.rows(), m.cols());
  for (unsigned i = 0; i < m.rows(); ++i)
    for (unsigned j = 0; j < m.cols(); ++j) out(i, j) = m(i, j).is_zero() ? 0.0 : evaluate(m(i, j), at);
  return out;
}

bool positive_definite_precisely(const GiNaC::matrix& A, const GiNaC::exmap& at) {
  const long saved = GiNaC::Digits;
  GiNaC::Digits = 60;
  bool definite = true;
  try {
    const unsigned n = A.rows();
    std::vector<std::vector<GiNaC::numeric>> a(n, std::vector<GiNaC::numeric>(n));
    GiNaC::numeric scale = 0;
    for (unsigned i = 0; i < n && definite; ++i)
      for (unsigned j = 0; j < n && definite; ++j) {
        const GiNaC::ex v = A(i, j).subs(at).evalf();
        if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real())
          definite = false;
        else
          a[i][j] = GiNaC::ex_to<GiNaC::numeric>(v);
        if (definite && i == j && abs(a[i][i]) > scale) scale = abs(a[i][i]);
      }
    const GiNaC::numeric floor = scale * GiNaC::numeric(1, 10).power(40);
    std::vector<GiNaC::numeric> d(n);
    std::vector<std::vector<GiNaC::numeric>> L(n, std::vector<GiNaC::numeric>(n));
    for (unsigned k = 0; k < n && definite; ++k) {
      GiNaC::numeric pivot = a[k][k];
      for (unsigned j = 0; j < k; ++j) pivot -= L[k][j] * L[k][j] * d[j];
      if (!(pivot > floor) || scale.is_zero()) {
        definite = false;
        break;
      }
      d[k] = pivot;
      for (unsigned i = k + 1; i < n; ++i) {
        GiNaC::numeric v = a[i][k];
        for (unsigned j = 0; j < k; ++j) v -= L[i][j] * L[k][j] * d[j];
        L[i][k] = v / pivot;
      }
    }
  } catch (const std::bad_alloc&) {
    GiNaC::Digits = saved;
    throw;
  } catch (const std::exception&) {
    definite = false;  // no value at this point: not shown definite
  }
  GiNaC::Digits = saved;
  return definite;
}

}  // namespace pcdgen
