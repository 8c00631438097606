#include "report/json_report.hpp"

#include "report/expression_format.hpp"
#include "report/zero_set_format.hpp"

namespace pcdgen {
namespace {

using nlohmann::json;

json names(const std::vector<NamedSymbol>& symbols) {
  json out = json::array();
  for (const auto& s : symbols) out.push_back(s.name);
  return out;
}

json expressions(const std::vector<GiNaC::ex>& v) {
  json out = json::array();
  for (const auto& e : v) out.push_back(sympy_text(e));
  return out;
}

// name -> value for the coordinates a target fixes; null where s floats (e.g. a formation).
json target_json(const Model& model, const std::vector<GiNaC::ex>& values, const std::vector<bool>& given) {
  json out = json::object();
  for (unsigned i = 0; i < model.n(); ++i)
    out[model.coordinate_name(i)] = given[i] ? json(sympy_text(values[i])) : json(nullptr);
  return out;
}

// A setting the spec gave, or null (the report shows the spec, not the runtime's defaults).
template <class Settings>
json given_number(const Given<Settings>& g, const char* key, double Settings::*member) {
  return g.has(key) ? json(g.value.*member) : json(nullptr);
}

json control_json(const Model& model) {
  const ControlGoal& c = model.control;
  json out;
  out["present"] = c.present;
  if (!c.present) return out;
  json target = json::object();
  for (unsigned i = 0; i < model.n(); ++i)
    if (c.target_given[i]) target[model.coordinate_name(i)] = sympy_text(c.target[i]);
  out["target"] = target;
  out["phi_s"] = sympy_text(c.phi_s);
  out["phi_s_origin"] = c.phi_s_origin;
  json gains = json::object();
  for (const auto& g : c.gains) gains[g.name.name] = g.value;
  for (const auto& [name, values] : c.gain_lists) gains[name] = values;
  out["gains"] = gains;
  auto stop = [](const Given<StopCriterion>& g) {
    json s = json::object();
    if (g.has("kappa")) s["kappa"] = g.value.kappa;
    if (g.has("phi")) s["phi"] = g.value.phi;
    return s;
  };
  if (!c.pbvc_profile.empty()) {
    json profile = json::object();
    for (unsigned i = 0; i < model.nr(); ++i) profile[model.r[i].name] = sympy_text(c.pbvc_profile[i]);
    out["pbvc"] = {
        {"profile", profile}, {"target", target_json(model, c.pbvc.target, c.pbvc.given)}, {"stop", stop(c.pbvc.stop)}};
  }
  if (!c.pbsc_switching.empty()) {
    json set = json::array();
    for (const auto& element : c.pbsc_switching) set.push_back(expressions(element));
    out["pbsc"] = {
        {"switching", set},
        {"target", target_json(model, c.pbsc.target, c.pbsc.given)},
        {"stop", stop(c.pbsc.stop)},
        {"delta_m", given_number(c.pbsc_thresholds, "delta_m", &SwitchingThresholds::delta_m)},
        {"eps_v", given_number(c.pbsc_thresholds, "eps_v", &SwitchingThresholds::eps_v)},
        {"eps_r", given_number(c.pbsc_thresholds, "eps_r", &SwitchingThresholds::eps_r)},
        {"separation", given_number(c.pbsc_thresholds, "separation", &SwitchingThresholds::manifold_separation)}};
  }
  return out;
}

// Per block: the exact rational-point certificate of the rank (analysis/rank_certificate.hpp).
json certificates_json(const RankCondition& r) {
  json out = json::array();
  for (std::size_t k = 0; k < r.certificates.size(); ++k) {
    const RankCertificate& c = r.certificates[k];
    if (!c.found) {
      out.push_back({{"found", false}, {"reason", c.reason}});
      continue;
    }
    out.push_back({{"found", true},
                   {"claimed", c.claimed},
                   {"rank", c.rank},
                   {"rows", r.certificate_rows[k]},
                   {"vectors", c.vectors},
                   {"minor", c.minor},
                   {"point", c.point}});
  }
  return out;
}

}  // namespace

// Per order, the list of per-block sets.
json singular_sets_json(const RankCondition& r) {
  json out = json::array();
  for (const auto& order : r.singular_set) out.push_back(zero_sets_json(order));
  return out;
}

json controllability_json(const Controllability& c, const Excitation& e, bool beta_zero) {
  auto margin = [](const ExcitationMargin& m) {
    if (!m.evaluated) return json{{"evaluated", false}, {"reason", m.reason}};
    return json{{"evaluated", true}, {"margin", m.margin}, {"dimension", m.dimension}, {"full_rank", m.full_rank}};
  };
  json excitation = {{"switching_set", margin(e.switching_set)}, {"profile", margin(e.profile)}};
  if (e.profile.evaluated) excitation["profile"]["window"] = e.profile_window;
  auto rank = [](const RankCondition& r) {
    return json{{"rank", r.rank},
                {"dimension", r.dimension},
                {"depth", r.depth},
                {"growth", r.growth},
                {"brackets", r.vectors},
                {"singular_set", singular_sets_json(r)},
                {"invariant_directions", r.invariant_directions},
                {"controllable", r.controllable},
                {"certified", r.certified()},
                {"certificates", certificates_json(r)}};
  };
  json lemma3 = rank(c.lemma3);
  lemma3["applies"] = beta_zero;  // Lemma 3 assumes a passive configuration decomposition
  return {{"lemma3", lemma3},
          {"chow", rank(c.chow)},
          {"agree", c.agree},
          {"constraint_singular_set", zero_sets_json(c.constraint_singular_set)},
          {"excitation", excitation}};
}

// A finding as data: which entry, its value, and the witness or the reason; 1-based like the texts.
json finding_json(const Finding& f) {
  json witness = nullptr;
  if (f.witness) witness = {{"point", f.witness->point}, {"value", f.witness->value}, {"exact", f.witness->exact}};
  return {{"matrix", f.matrix},
          {"row", f.row + 1},
          {"column", f.column + 1},
          {"row_name", f.row_name},
          {"column_name", f.column_name},
          {"value", sympy_text(f.value)},
          {"verdict", f.witness ? "nonzero" : "not decided"},
          {"witness", witness},
          {"reason", f.witness ? json(nullptr) : json(f.reason)}};
}

json claim_json(const Claim& c) {
  json witness = nullptr, undecided = nullptr;
  if (c.witness)
    witness = {{"entry", c.witness->entry},
               {"point", c.witness->point},
               {"value", c.witness->value},
               {"exact", c.witness->exact}};
  if (c.symbolic == Verdict::not_decided) undecided = {{"step", c.undecided}, {"evidence", c.evidence}};
  return {{"id", c.id},
          {"statement", c.statement},
          {"holds", truth_text(c.holds())},
          {"symbolic", verdict_text(c.symbolic)},
          {"method", c.method},
          {"numeric", c.numeric},
          {"samples", c.samples},
          {"numeric_residual", c.residual},
          {"failures", c.failures},
          {"at_parameter_values", c.at_parameter_values},
          {"witness", witness},
          {"undecided", undecided}};
}

json analysis_json(const Model& model, const Decomposition& d, const std::string& spec_hash) {
  json out;
  out["pcdgen_version"] = PCDGEN_VERSION;
  out["spec"] = {{"file", model.file}, {"hash", spec_hash}};
  out["system"] = model.system;
  out["description"] = model.description;
  out["agents"] = model.agent_count;
  json velocities = names(model.ds);
  for (const auto& v : model.dr) velocities.push_back(v.name);
  out["coordinates"] = {
      {"s", names(model.s)}, {"r", names(model.r)}, {"velocities", velocities}, {"velocity_rule", "d<coordinate>"}};
  out["dimensions"] = {
      {"n", model.n()}, {"s", model.ns()}, {"r", model.nr()}, {"constraints", model.p()}, {"nu_s", d.Ds.cols()}};
  json parameters = json::object(), details = json::object();
  for (const auto& p : model.parameters) {
    parameters[p.name.name] = p.value;
    details[p.name.name] = {{"unit", p.unit}, {"description", p.description}, {"agent", p.agent}};
  }
  out["parameters"] = parameters;
  out["parameter_details"] = details;
  json tau = json::array();
  for (unsigned i = 0; i < model.n(); ++i) tau.push_back(sympy_text(model.tau(i, 0)));
  out["actuation"] = {{"inputs", names(model.inputs)}, {"tau", tau}};
  out["potential_energy"] = sympy_text(model.V);
  out["matrices"] = {
      {"M", matrix_json(model.M)},    {"C", matrix_json(d.C)},       {"As", matrix_json(model.constraint_s)},
      {"Ds", matrix_json(d.Ds)},      {"beta", matrix_json(d.beta)}, {"S", matrix_json(d.S)},
      {"Hs", matrix_json(d.Hs)},      {"Hr", matrix_json(d.Hr)},     {"Qs", matrix_json(d.Qs)},
      {"Qsr", matrix_json(d.Qsr)},    {"Qrs", matrix_json(d.Qrs)},   {"Qr", matrix_json(d.Qr)},
      {"M2tDs", matrix_json(d.M2tDs)}};
  out["basis"] = {{"normalized", d.normalized},
                  {"note", d.normalized ? "Ds orthonormalised (DsᵀDs = I) by Gram-Schmidt"
                                        : "Ds is the exact null-space basis of As with denominators and common factors "
                                          "cleared; not normalised. β, Hr, Qr and κs do not depend on the basis; "
                                          "Hs, Qs, Qsr, Qrs and νs do."}};
  {
    json validity = json::array();
    for (std::size_t i = 0; i < d.basis_validity.size(); ++i)
      validity.push_back({{"valid", validity_text(d.basis_validity[i])}, {"reason", d.basis_reason[i]}});
    out["basis"]["validity"] = validity;
    out["basis"]["degeneracy_set"] = zero_sets_json(d.basis_degeneracy);
  }
  json blocks = json::array();
  for (std::size_t i = 0; i < d.blocks.size(); ++i) {
    json s = json::array(), r = json::array();
    for (unsigned k : d.blocks[i].s) s.push_back(model.s[k].name);
    for (unsigned k : d.blocks[i].r) r.push_back(model.r[k].name);
    json rows = json::array();
    for (unsigned k : d.blocks[i].rows) rows.push_back(k + 1);
    blocks.push_back({{"s", s}, {"r", r}, {"constraint_rows", rows}, {"det_M", sympy_text(d.det_M[i])}});
  }
  out["blocks"] = blocks;

  json structure_claims = json::array(), violations = json::array();
  for (const auto& c : d.structure) {
    structure_claims.push_back(claim_json(c));
    for (const auto& f : c.failures) violations.push_back(c.statement + ": " + f);
  }
  json prop1_claims = json::array();
  for (const auto& c : d.prop1) prop1_claims.push_back(claim_json(c));
  json lemma1 = claim_json(d.lemma1);
  lemma1["holds"] = truth_text(d.beta_verdict);  // Lemma 1's condition M2ᵀDs = 0, hence β = 0
  lemma1["beta_zero"] = truth_text(d.beta_verdict);
  lemma1["equivalence_verified"] = truth_text(d.lemma1.holds());
  lemma1["nonzero_entries"] = finding_texts(d.beta_nonzero);
  lemma1["undecided_entries"] = finding_texts(d.beta_undecided);
  json findings = json::array();
  for (const auto* list : {&d.beta_nonzero, &d.beta_undecided})
    for (const Finding& f : *list) findings.push_back(finding_json(f));
  lemma1["findings"] = findings;
  lemma1["verdict"] = d.beta_verdict == Truth::yes
                          ? "β = 0: passive configuration decomposition (Th. 1); Theorems 2 and 3 apply"
                      : d.beta_verdict == Truth::no
                          ? "β ≠ 0: geometric phase present; no passive configuration decomposition, so Theorems 2 "
                            "and 3 do not apply"
                          : "β = 0 not decided: an entry is neither proved zero nor refuted at a rational point; "
                            "Theorems 2 and 3 are not established";
  std::string why;
  const Truth applies = d.theorems_2_3_apply(&why);
  out["checks"] = {
      {"structure", {{"ok", truth_text(d.structure_ok())}, {"violations", violations}, {"claims", structure_claims}}},
      {"lemma1", lemma1},
      {"prop1", {{"holds", truth_text(d.prop1_holds())}, {"claims", prop1_claims}}},
      {"basis", {{"valid", truth_text(d.basis_valid())}, {"degeneracy_set", zero_sets_json(d.basis_degeneracy)}}},
      {"theorems_2_3_apply", truth_text(applies)},
      {"theorems_2_3_reason", why}};
  out["control"] = control_json(model);
  json bounds = json::object();
  for (unsigned i = 0; i < model.nr(); ++i)
    if (model.r_bounded[i]) bounds[model.r[i].name] = {model.r_bounds[i].first, model.r_bounds[i].second};
  out["bounds"] = bounds;
  const SimulationSetup& sim = model.simulation;
  out["simulation"] = {{"q0", expressions(sim.q0)},
                       {"dq0", expressions(sim.dq0)},
                       {"t_final", sim.t_final},
                       {"dt", sim.dt},
                       {"control_rate", sim.control_rate}};
  return out;
}

}  // namespace pcdgen
