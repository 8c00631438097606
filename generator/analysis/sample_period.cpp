#include "analysis/sample_period.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "analysis/numeric.hpp"

namespace pcdgen {

std::string SamplePeriodWarning::text() const {
  return fmt::format(
      "the control period is long for the gains: {}·T/{} = {:.3g} at {} ({}: {}); a control rate above {:.3g} Hz "
      "keeps it below 1",
      gain, entry, ratio, at, ratio >= 2 ? "at least 2" : "above 1",
      ratio >= 2 ? "the sampled damping diverges"
                 : "the damping reverses the velocity within one sample, the "
                   "command chatters",
      rate_for_one);
}

std::vector<SamplePeriodWarning> sample_period_warnings(const Model& model, const Decomposition& d,
                                                        const ControlTerms& terms, double period) {
  std::vector<SamplePeriodWarning> worst;
  auto consider = [&](const std::string& gain, double k, const std::string& entry, const GiNaC::ex& H,
                      const SamplePoint& at, std::size_t slot) {
    const double h = evaluate(H, at.values);
    if (!(h > 0) || !(k > 0)) return;  // definiteness is the analysis's claim, not this warning's
    const double ratio = k * period / h;
    if (worst[slot].ratio < ratio) worst[slot] = {gain, entry, ratio, k / h, at.describe_r(model)};
  };
  const unsigned nu = d.Hs.rows(), nr = d.Hr.rows();
  worst.assign(nu + nr, {});
  Sampler sampler(model, 20170317u);
  for (int k = 0; k < 16; ++k) {
    const SamplePoint at = sampler.next();
    // Both controllers' gains (each may set its own): the stricter one decides.
    for (const auto& [own, controller] : {std::pair{&terms.pbvc_gains, "PBVC"}, {&terms.pbsc_gains, "PBSC"}}) {
      const bool shared = own->bs == terms.bs && own->kd == terms.kd;
      const std::string of = shared ? "" : fmt::format(" of {}", controller);
      for (unsigned j = 0; j < nu && j < own->bs.size(); ++j)
        consider("bs" + of, own->bs[j], fmt::format("Hs[{},{}]", j + 1, j + 1), d.Hs(j, j), at, j);
      for (unsigned i = 0; i < nr && i < own->kd.size(); ++i)
        consider("kd" + of, own->kd[i], fmt::format("Hr[{0},{0}]", model.r[i].name), d.Hr(i, i), at, nu + i);
    }
  }
  std::vector<SamplePeriodWarning> out;
  for (const SamplePeriodWarning& w : worst)
    if (w.ratio > 1) out.push_back(w);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.ratio > b.ratio; });
  return out;
}

}  // namespace pcdgen
