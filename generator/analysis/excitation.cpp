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
    e.switching_set = margin(weight, excitation_gramian(weight, Ds, spec_switching_points(model)));
  }
  if (c.pbvc_profile.empty()) {
    e.profile.reason = "the spec has no PBVC profile";
  } else {
    e.profile_window = model.simulation.t_final;
    const GiNaC::exmap pbvc = pbvc_values(model);
    const ExcitationWeight weight = excitation_weight(model, pbvc);
    std::vector<Eigen::VectorXd> samples;  // r_o(t) at the averaging instants
    for (int k = 0; k < kProfileSamples; ++k) {
      GiNaC::exmap time = pbvc;
      time[model.time] = GiNaC::numeric(k * e.profile_window / kProfileSamples);
      Eigen::VectorXd r(nr);
      for (unsigned i = 0; i < nr; ++i) r(i) = evaluate(c.pbvc_profile[i], time);
      samples.push_back(r);
    }
    e.profile = margin(weight, excitation_gramian(weight, Ds, samples) / kProfileSamples);
  }
  return e;
}

}  // namespace pcdgen
