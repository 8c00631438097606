// The traction block (spec/traction_block.hpp) over the agent template, then stacked: each
// contact's normal force N and the force it must transmit, as expressions.
#include <fmt/format.h>

#include <set>

#include "model/builder.hpp"
#include "spec/traction_block.hpp"

namespace pcdgen {
namespace model_building {

namespace {

bool has_any(const ex& e, const std::vector<NamedSymbol>& symbols) {
  for (const auto& s : symbols)
    if (e.has(s.symbol)) return true;
  return false;
}

}  // namespace

void Builder::parse_traction() {
  const TractionSpec& block = spec_.traction;
  if (!block.present) return;
  const unsigned p = template_A_.rows();
  SymbolTable table = template_table(true);
  for (unsigned row = 0; row < p; ++row) {
    const std::string name = multiplier_name(row);
    if (table.symbols.count(name)) {
      error(block.where, fmt::format("traction: '{}' is constraint row {}'s multiplier in this block, but the spec "
                                     "declares '{}' already; rename that",
                                     name, row + 1, name));
      return;
    }
    template_multipliers_.push_back({name, GiNaC::symbol(name), block.where});
    table.symbols[name] = template_multipliers_.back().symbol;
  }
  const auto base = explainer(true);
  table.explain_unknown = [base, p](const std::string& name) {
    if (name.rfind("lambda", 0) == 0)
      return p == 1 ? std::string("the constraint has one row: its multiplier is lambda1")
                    : fmt::format("the constraint has {} rows: their multipliers are lambda1 … lambda{}", p, p);
    return base(name);
  };
  std::set<std::string> names;
  for (const TractionContact& c : block.contacts) {
    if (!names.insert(c.name.text).second) {
      error(c.name.where, fmt::format("traction.contacts: '{}' is given twice", c.name.text));
      continue;
    }
    Contact out{c.name.text, 0, {}, c.mu.value_or(block.mu), c.name.where};
    try {
      out.normal = parse_expression(c.normal, table);
      for (const ExprText& f : c.force) out.force.push_back(parse_expression(f, table));
    } catch (const SpecError& e) {
      errors_.push_back(e);
      continue;
    }
    // N is the weight's share on the contact: of the parameters and the configuration alone.
    if (has_any(out.normal, t_.inputs) || has_any(out.normal, template_multipliers_) || has_any(out.normal, t_.ds) ||
        has_any(out.normal, t_.dr)) {
      error(c.normal.where, fmt::format("traction.contacts.{}.normal may use the parameters and coordinates only "
                                        "(the spec's mass distribution), not inputs, velocities or multipliers",
                                        c.name.text));
      continue;
    }
    check_defined(out.normal, c.normal.where);
    for (std::size_t i = 0; i < out.force.size(); ++i) check_defined(out.force[i], c.force[i].where);
    // A normal force of the parameters alone is checked here; one that varies with q, by the
    // simulator at every sample (a ratio against N ≤ 0 is reported as infinite).
    const ex at_values = out.normal.subs(template_parameter_values()).evalf();
    if (GiNaC::is_a<GiNaC::numeric>(at_values) && !(GiNaC::ex_to<GiNaC::numeric>(at_values).to_double() > 0)) {
      error(c.normal.where, fmt::format("traction.contacts.{}.normal = {} at the parameters' values; a contact "
                                        "that transmits force presses on the ground (N > 0)",
                                        c.name.text, GiNaC::ex_to<GiNaC::numeric>(at_values).to_double()));
      continue;
    }
    template_contacts_.push_back(std::move(out));
  }
}

void Builder::stack_traction() {
  if (template_contacts_.empty()) return;
  const int N = model_.agent_count;
  model_.traction.command_margin = spec_.traction.command_margin;
  if (N == 0) {
    model_.traction.multipliers = template_multipliers_;
    model_.traction.contacts = template_contacts_;
    return;
  }
  // Agent k's symbol for each template symbol, by its stacked name (x → x3; a shared parameter
  // stays itself).
  std::map<std::string, ex> stacked;
  for (const auto* group : {&model_.s, &model_.r, &model_.ds, &model_.dr, &model_.inputs})
    for (const auto& c : *group) stacked[c.name] = c.symbol;
  for (const auto& par : model_.parameters) stacked[par.name.name] = par.name.symbol;
  const unsigned p = static_cast<unsigned>(template_multipliers_.size());
  for (int k = 0; k < N; ++k) {
    GiNaC::exmap map;
    const std::string index = std::to_string(k + 1);
    for (const auto* group : {&t_.s, &t_.r, &t_.ds, &t_.dr, &t_.inputs})
      for (const auto& c : *group) map[c.symbol] = stacked.at(c.name + index);
    for (const auto& par : t_.parameters)
      if (spec_.agents.parameters.count(par.name.name)) map[par.name.symbol] = stacked.at(par.name.name + index);
    for (unsigned row = 0; row < p; ++row) {
      const NamedSymbol& lambda = template_multipliers_[row];
      const std::string name = multiplier_name(static_cast<unsigned>(k) * p + row);
      model_.traction.multipliers.push_back({name, GiNaC::symbol(name), lambda.where});
      map[lambda.symbol] = model_.traction.multipliers.back().symbol;
    }
    for (const Contact& c : template_contacts_) {
      Contact out{c.name + index, c.normal.subs(map), {}, c.mu, c.where};
      for (const ex& f : c.force) out.force.push_back(f.subs(map));
      model_.traction.contacts.push_back(std::move(out));
    }
  }
}

}  // namespace model_building
}  // namespace pcdgen
