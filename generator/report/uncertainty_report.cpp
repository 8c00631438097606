#include "report/uncertainty_report.hpp"

#include <fmt/format.h>

#include "report/expression_format.hpp"

namespace pcdgen {

nlohmann::json uncertainty_json(const Model& model, const UncertaintyStructure& u) {
  nlohmann::json parameters = nlohmann::json::array();
  for (unsigned k : u.parameters) {
    const ParameterSymbol& p = model.parameters[k];
    parameters.push_back({{"name", p.name.name}, {"value", p.value}, {"lower", p.lower}, {"upper", p.upper}});
  }
  nlohmann::json out = {
      {"parameters", parameters},
      {"available", u.available()},
      {"verdict", u.parameters.empty() ? nlohmann::json(nullptr) : nlohmann::json(truth_text(u.verdict))},
      {"reason", u.reason}};
  if (u.available()) {
    nlohmann::json derivatives = nlohmann::json::object();
    for (std::size_t k = 0; k < u.dQsr.size(); ++k)
      derivatives[model.parameters[u.parameters[k]].name.name] = matrix_json(u.dQsr[k]);
    out["dQsr"] = derivatives;
  }
  return out;
}

std::string uncertainty_markdown(const Model& model, const UncertaintyStructure& u) {
  if (u.parameters.empty()) return "";
  std::string md = "## Uncertain parameters (Sec. IV-D)\n\n| parameter | value | bounds |\n|---|---|---|\n";
  for (unsigned k : u.parameters) {
    const ParameterSymbol& p = model.parameters[k];
    md += fmt::format("| {} | {:.6g} | [{:.6g}, {:.6g}] |\n", p.name.name, p.value, p.lower, p.upper);
  }
  md += fmt::format(
      "\nAdaptive PBVC and robust PBSC (S, SᵀB and Sᵀ(τ0 − ∂V/∂q) free of them, Qsr affine in them): {} — {}\n",
      verdict_mark(u.parameters.empty() ? Truth::not_decided : u.verdict), u.reason);
  if (u.available())
    for (std::size_t k = 0; k < u.dQsr.size(); ++k)
      for (unsigned i = 0; i < u.dQsr[k].rows(); ++i)
        for (unsigned j = 0; j < u.dQsr[k].cols(); ++j)
          if (!u.dQsr[k](i, j).is_zero())
            md += fmt::format("- ∂Qsr({}, {})/∂{} = {}\n", i, j, model.parameters[u.parameters[k]].name.name,
                              math_text(u.dQsr[k](i, j)));
  return md + "\n";
}

}  // namespace pcdgen
