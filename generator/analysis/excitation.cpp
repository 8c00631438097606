#include "analysis/excitation.hpp"

#include "analysis/gramian.hpp"
#include "analysis/numeric.hpp"

namespace pcdgen {

using GiNaC::ex;

Excitation analyse_excitation(const Model& model, const Decomposition& d) {
  Excitation e;
  const ControlGoal& c = model.control;
  const unsigned nr = model.nr();
  if (c.pbsc_switching.empty() && c.pbvc_profile.empty()) {
    e.switching_set.reason = e.profile.reason = "the spec has neither a PBSC switching set nor a PBVC profile";
    return e;
  }
  if (!c.present || c.phi_s.is_zero()) {
    e.switching_set.reason = e.profile.reason = "the spec has no navigation potential ϕs";
    return e;
  }
  const DsField Ds(model, d);
  const GiNaC::exmap at = model.parameter_values();
  auto term = [&](const ExcitationWeight& weight, const Eigen::VectorXd& r) {
    const Eigen::MatrixXd KD = weight.K * Ds.value(r);
    return Eigen::MatrixXd(KD * KD.transpose());
  };
  auto margin = [&](const ExcitationWeight& weight, const Eigen::MatrixXd& G) {
    ExcitationMargin m;
    const GramianMargin g = margin_on_range(weight.U, G);
    m.evaluated = true;
    m.margin = g.margin;
    m.full_rank = g.full_rank;
    m.dimension = static_cast<unsigned>(weight.U.cols());
    m.weighted = weight.quadratic;
    return m;
  };
  if (c.pbsc_switching.empty()) {
    e.switching_set.reason = "the spec has no PBSC switching set";
  } else {
    const ExcitationWeight weight = excitation_weight(model, pbsc_values(model));
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(model.ns(), model.ns());
    for (const auto& point : c.pbsc_switching) {
      Eigen::VectorXd r(nr);  // switching values may name parameters (l = d): evaluate them first
      for (unsigned i = 0; i < nr; ++i) r(i) = evaluate(point[i], at);
      G += term(weight, r);
    }
    e.switching_set = margin(weight, G);
  }
  if (c.pbvc_profile.empty()) {
    e.profile.reason = "the spec has no PBVC profile";
  } else {
    e.profile_window = model.simulation.t_final;
    const ExcitationWeight weight = excitation_weight(model, pbvc_values(model));
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(model.ns(), model.ns());
    for (int k = 0; k < kProfileSamples; ++k) {
      GiNaC::exmap time = pbvc_values(model);
      time[model.time] = GiNaC::numeric(k * e.profile_window / kProfileSamples);
      Eigen::VectorXd r(nr);
      for (unsigned i = 0; i < nr; ++i) r(i) = evaluate(c.pbvc_profile[i], time);
      G += term(weight, r) / kProfileSamples;
    }
    e.profile = margin(weight, G);
  }
  return e;
}

}  // namespace pcdgen
