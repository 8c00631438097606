#pragma once
// Internal to model/: the state of one Spec -> Model build (model/build_model.hpp is the interface).
// build() in build_model.cpp is the order of the steps; each responsibility defines its member
// functions in its own file:
//   build_model.cpp      the steps in order, locating errors (guarded, check_defined, constant)
//   build_names.cpp      declared and indexed names, symbol tables, spec keys -> coordinates
//   build_mechanics.cpp  the agent template's M (from T or given), V, constraint rows, tau
//   build_agents.cpp     the template stacked once per agent (Sec. V-C)
//   build_control.cpp    gains, targets, potentials (formation, eq. 36), PBVC and PBSC settings
//   build_setup.cpp      simulation, design, actuators and bounds
#include <ginac/ginac.h>

#include <functional>
#include <map>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "model/model.hpp"
#include "spec/diagnostic.hpp"
#include "spec/spec.hpp"
#include "symbolic/expression_parser.hpp"

namespace pcdgen::model_building {

using GiNaC::ex;

// Symbols of one agent (or of the single system): coordinates, velocities, parameters, inputs.
struct AgentSymbols {
  std::vector<NamedSymbol> s, r, ds, dr, inputs;
  std::vector<ParameterSymbol> parameters;
};

class Builder {
 public:
  explicit Builder(const Spec& spec) : spec_(spec) {}

  Model build();

 private:
  // build_model.cpp
  Model build_checked();
  void check_size();
  void error(const SourceLocation& where, const std::string& message) { errors_.emplace_back(where, message); }
  static std::string undefined_reason(const std::exception& e);
  template <class F>
  bool guarded(const SourceLocation& where, F&& work);
  void check_defined(const ex& e, const SourceLocation& where, bool stacked = false);
  std::optional<double> constant(const ExprText& text, const SymbolTable& table);

  // build_names.cpp
  void check_names();
  void make_template_symbols();
  void check_global_names();
  void check_uncertain_parameters();
  std::function<std::string(const std::string&)> explainer(bool inputs_allowed) const;
  // For expressions over the stacked system: a per-agent name used without its agent's index.
  std::function<std::string(const std::string&)> stacked_explainer(bool coordinates) const;
  SymbolTable template_table(bool with_inputs) const;
  GiNaC::exmap template_parameter_values() const;
  std::vector<ex> template_velocities() const;
  std::string velocity_list(const ex& e) const;
  SymbolTable constants_table() const;
  SymbolTable global_table(bool coordinates, bool with_time) const;
  std::vector<unsigned> coordinates_named(const std::string& key, bool shape_only) const;
  std::vector<ex> coordinate_values(const std::map<std::string, AgentValues>& given, const std::string& what,
                                    const std::vector<ex>& defaults, std::vector<bool>* given_mask, bool shape_only);

  // build_mechanics.cpp
  GiNaC::matrix inertia_matrix(const SymbolTable& table);
  void kinetic_energy_terms(const ex& T, GiNaC::matrix& M, const ExprText& text);
  void check_inertia_depends_only_on_r();
  ex potential_energy(const SymbolTable& table);
  GiNaC::matrix constraint_rows(const SymbolTable& table);
  void constraint_row(unsigned i, const ExprText& text, const SymbolTable& table, GiNaC::matrix& A);
  GiNaC::matrix generalized_forces(const SymbolTable& table);

  // build_agents.cpp
  void stack_agents();
  void find_angles();  // build_angles.cpp

  // build_control.cpp
  void read_gains();
  void read_control();
  void free_shape_coordinates();  // build_control.cpp
  void formation_potential(const Formation& f);
  // build_obstacles.cpp: the barrier factor of ϕs, and the initial state checked against it
  void obstacle_potential(const ObstaclesSpec& o);
  void check_obstacles_at_start();

  // build_traction.cpp: the traction block parsed over the agent template, then stacked
  void parse_traction();
  void stack_traction();

  // build_units.cpp: the units block over the stacked coordinates and inputs
  void read_units();

  // build_setup.cpp
  void read_simulation();
  void read_design();
  void read_actuators();
  void add_rotor_inertia();
  void read_bounds();

  const Spec& spec_;
  std::vector<SpecError> errors_;
  // The agent template (the whole system when there are no agents), before stacking.
  AgentSymbols t_;
  GiNaC::matrix template_M_, template_A_, template_tau_;
  ex template_V_ = 0;
  std::vector<SourceLocation> constraint_where_;
  SourceLocation inertia_where_;
  std::vector<std::vector<SourceLocation>> inertia_entry_where_;  // inertia_matrix's entries (empty for T)
  std::vector<Contact> template_contacts_;
  std::vector<NamedSymbol> template_multipliers_;
  Model model_;
};

// Runs the work on one spec expression: a GiNaC/CLN exception that only arises once it is
// expanded, simplified or evaluated (1/(sin(x)^2 + cos(x)^2 - 1), 1/(m - 2) at m = 2) becomes a
// located error at that expression instead of an internal one.
template <class F>
bool Builder::guarded(const SourceLocation& where, F&& work) {
  try {
    work();
    return true;
  } catch (const SpecError& e) {
    errors_.push_back(e);
  } catch (const SpecErrors&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    error(where, "the expression is undefined (" + undefined_reason(e) + " after simplification)");
  }
  return false;
}

}  // namespace pcdgen::model_building
