#include "emit/system_emitter.hpp"

#include "emit/header_view.hpp"
#include "emit/stored_patterns.hpp"
#include "emit/system_bodies.hpp"
#include "emit/system_names.hpp"
#include "emit/template_renderer.hpp"

namespace pcdgen {

// Names, then every body as symbolic data, then the view model that renders them into the
// template: no stage reads text another wrote.
EmittedFiles emit_system(const Model& model, const Decomposition& d, const ControllerPlan& plan,
                         const EmitOptions& options) {
  const StoredPatterns patterns(model, d, plan.terms());
  const SystemNames names(model, d, plan.terms(), options.choices);
  const SystemBodies bodies = system_bodies(model, d, plan, names, patterns, options.choices);
  const HeaderData h = header_view(model, d, plan, options, patterns, names, bodies);
  EmittedFiles files;
  files[model.system + "/" + model.system + ".hpp"] = render_template("system.hpp.mustache", h.data, h.keys);
  return files;
}

}  // namespace pcdgen
