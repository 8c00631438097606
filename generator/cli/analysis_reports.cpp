#include "cli/analysis_reports.hpp"

#include <new>
#include <optional>

#include "analysis/control_terms.hpp"
#include "analysis/controllability.hpp"
#include "analysis/excitation.hpp"
#include "analysis/navigation.hpp"
#include "analysis/parameter_uncertainty.hpp"
#include "design/design.hpp"
#include "io/budget.hpp"
#include "report/design_report.hpp"
#include "report/json_report.hpp"
#include "report/markdown_report.hpp"
#include "report/obstacles_report.hpp"
#include "report/uncertainty_report.hpp"
#include "spec/diagnostic.hpp"

namespace pcdgen::cli {

AnalysisReports analysis_reports(const Spec& spec, const Model& model, const Decomposition& d,
                                 const AnalysisReportOptions& options) {
  const std::string& hash = spec.content_hash;  // of the bytes that were parsed (the spec is read once)
  std::optional<budget::Phase> phase(std::in_place, "controllability");
  const Controllability controllability = analyse_controllability(model, d, options.zero_sets);
  const Excitation excitation = analyse_excitation(model, d);
  phase.emplace("obstacles (critical points of ϕs)");
  const NavigationAnalysis navigation = analyse_navigation(model);
  phase.emplace("design");
  std::optional<Design> design;
  std::string design_skipped;
  // Ipopt's dense problems grow with the square of the coordinates: a 64-robot formation takes
  // over a minute, so large systems get their design from `pcdgen design` (or --design).
  const bool wanted = !model.control.pbsc_switching.empty() || spec.design.present;
  if (!options.no_design && (options.force_design || (wanted && model.n() <= 24))) {
    try {
      // Controllers need full actuation and β = 0; where they cannot exist there is nothing to design.
      const ControlTerms terms = derive_control_terms(model, d);
      design = design_system(model, d, terms, DesignOptions{}, &navigation);
    } catch (const SpecErrors& e) {
      design_skipped = e.errors().front().what();
    } catch (const std::bad_alloc&) {  // the memory limit ends the run (exit 1), see main.cpp
      throw;
    } catch (const std::exception& e) {  // the design must not take the analysis down with it
      design_skipped = std::string("internal error in the design: ") + e.what();
    }
  }
  phase.emplace("uncertainty (Sec. IV-D)");
  const UncertaintyStructure uncertainty = analyse_uncertainty(model, d);
  phase.emplace("reports");
  AnalysisReports r;
  r.markdown = analysis_markdown(model, d, hash) + controllability_markdown(model, d, controllability, excitation) +
               uncertainty_markdown(model, uncertainty);
  r.markdown += obstacles_markdown(model, navigation);
  if (design) r.markdown += design_markdown(model, *design);
  if (!design_skipped.empty()) r.markdown += "## Suggested design\n\nNot designed: " + design_skipped + "\n";
  if (!options.json) return r;
  r.json = analysis_json(model, d, hash);
  r.json["controllability"] = controllability_json(controllability, excitation, d.beta_zero());
  r.json["uncertainty"] = uncertainty_json(model, uncertainty);
  if (navigation.present) r.json["obstacles"] = obstacles_json(model, navigation);
  if (design) r.json["controllability"]["design"] = design_json(model, *design);
  if (!design_skipped.empty()) r.json["controllability"]["design"] = {{"evaluated", false}, {"reason", design_skipped}};
  return r;
}

}  // namespace pcdgen::cli
