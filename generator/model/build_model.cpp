#include "model/build_model.hpp"

#include "model/builder.hpp"

#include <fmt/format.h>

#include <new>

#include "spec/limits.hpp"
#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace model_building {

Model Builder::build() {
  try {
    return build_checked();
  } catch (const SpecErrors&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // Not expected (each expression's own failures are located below), but never exit 3 for a spec.
    throw SpecErrors({SpecError({spec_.file, 1, 1}, "the model cannot be built: " + undefined_reason(e))});
  }
}

// The steps in order; errors are collected and thrown at the points where later steps would
// need what failed (names before symbols, the template's mechanics before stacking).
Model Builder::build_checked() {
  check_names();  // build_names.cpp
  check_size();
  if (!errors_.empty()) throw SpecErrors(errors_);
  make_template_symbols();
  const SymbolTable table = template_table(false);
  template_M_ = inertia_matrix(table);  // build_mechanics.cpp
  check_inertia_depends_only_on_r();
  template_V_ = potential_energy(table);
  template_A_ = constraint_rows(table);
  template_tau_ = generalized_forces(template_table(true));
  parse_traction();  // build_traction.cpp
  if (!errors_.empty()) throw SpecErrors(errors_);
  stack_agents();  // build_agents.cpp
  stack_traction();
  find_angles();         // build_angles.cpp
  read_units();          // build_units.cpp
  read_gains();          // build_control.cpp
  check_global_names();  // build_names.cpp
  check_uncertain_parameters();
  read_actuators();  // build_setup.cpp
  read_bounds();
  read_control();              // build_control.cpp
  read_simulation();           // build_setup.cpp
  check_obstacles_at_start();  // build_obstacles.cpp
  read_design();
  if (!errors_.empty()) throw SpecErrors(errors_);
  return std::move(model_);
}

void Builder::check_size() {
  const long per_agent = static_cast<long>(spec_.s.size() + spec_.r.size());
  const long total = per_agent * std::max(1, spec_.agents.count);
  if (total > spec_limits().coordinates)
    error(spec_.agents.count > 0 ? spec_.agents.where : spec_.s.front().where,
          fmt::format("the system has {} coordinates, beyond the limit {}", total, limit_hint("coordinates")));
}

// GiNaC's and CLN's messages ("power::eval(): division by zero") in the spec's terms.
std::string Builder::undefined_reason(const std::exception& e) {
  const std::string what = e.what();
  if (what.find("division by zero") != std::string::npos) return "division by zero";
  return what;
}

// The expression has a value: its exact normal form exists and so does its value at the
// parameters' spec values.
// (Parameters of the agent template before stacking, the model's parameters and gains after.)
void Builder::check_defined(const ex& e, const SourceLocation& where, bool stacked) {
  guarded(where, [&] { (void)simplify(e); });
  try {
    (void)e.subs(stacked ? model_.parameter_values() : template_parameter_values()).evalf();
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& x) {
    error(where, "the expression is undefined at the parameters' values (" + undefined_reason(x) + ")");
  }
}

// A number-valued expression (numbers, pi, parameters and gains at their defaults).
std::optional<double> Builder::constant(const ExprText& text, const SymbolTable& table) {
  try {
    const ex e = parse_expression(text, table).subs(model_.parameter_values()).evalf();
    if (!GiNaC::is_a<GiNaC::numeric>(e) || !GiNaC::ex_to<GiNaC::numeric>(e).is_real()) {
      error(text.where, "'" + text.text + "' must evaluate to a real number");
      return std::nullopt;
    }
    return GiNaC::ex_to<GiNaC::numeric>(e).to_double();
  } catch (const SpecError& e) {
    errors_.push_back(e);
    return std::nullopt;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    error(text.where, "'" + text.text + "' is undefined at the parameters' values (" + undefined_reason(e) + ")");
    return std::nullopt;
  }
}

}  // namespace model_building

Model build_model(const Spec& spec) { return model_building::Builder(spec).build(); }

}  // namespace pcdgen
