// The agent template stacked once per agent (Sec. V-C).
#include "model/builder.hpp"

namespace pcdgen {
namespace model_building {

// Agent k's copy of each template symbol (x -> x<k>), stacked as in Sec. V-C:
// s = [s of agent 1; s of agent 2; ...], r = [r of agent 1; ...].
void Builder::stack_agents() {
  model_.system = spec_.system.text;
  model_.file = spec_.file;
  model_.description = spec_.description;
  model_.inertia_where = inertia_where_;
  const int N = spec_.agents.count;
  model_.agent_count = N;
  if (N == 0) {
    model_.s = t_.s, model_.r = t_.r, model_.ds = t_.ds, model_.dr = t_.dr;
    model_.inputs = t_.inputs, model_.parameters = t_.parameters;
    model_.M = template_M_, model_.V = template_V_, model_.constraint_s = template_A_;
    model_.tau = template_tau_, model_.constraint_where = constraint_where_;
    return;
  }
  const unsigned ns = static_cast<unsigned>(t_.s.size()), nr = static_cast<unsigned>(t_.r.size());
  const unsigned nt = ns + nr, p = template_A_.rows();
  auto indexed = [](const NamedSymbol& c, int k) {
    const std::string name = c.name + std::to_string(k);
    return NamedSymbol{name, GiNaC::symbol(name), c.where};
  };
  std::vector<GiNaC::exmap> maps(N);
  for (const auto& par : t_.parameters)
    if (!spec_.agents.parameters.count(par.name.name)) model_.parameters.push_back(par);
  for (int k = 0; k < N; ++k) {
    auto copy = [&](const std::vector<NamedSymbol>& from, std::vector<NamedSymbol>& to) {
      for (const auto& c : from) {
        to.push_back(indexed(c, k + 1));
        maps[k][c.symbol] = to.back().symbol;
      }
    };
    copy(t_.s, model_.s);
    copy(t_.r, model_.r);
    copy(t_.ds, model_.ds);
    copy(t_.dr, model_.dr);
    copy(t_.inputs, model_.inputs);
    for (const auto& par : t_.parameters) {
      const auto per_agent = spec_.agents.parameters.find(par.name.name);
      if (per_agent == spec_.agents.parameters.end()) continue;
      ParameterSymbol copy_of = par;
      copy_of.name = indexed(par.name, k + 1);
      copy_of.value = per_agent->second[k];
      if (copy_of.uncertain) set_uncertain_bounds(copy_of);
      copy_of.agent = k + 1;
      maps[k][par.name.symbol] = copy_of.name.symbol;
      model_.parameters.push_back(copy_of);
    }
  }
  const unsigned n = nt * N;
  auto global = [&](unsigned i, int k) { return i < ns ? k * ns + i : N * ns + k * nr + (i - ns); };
  model_.M = GiNaC::matrix(n, n);
  model_.constraint_s = GiNaC::matrix(p * N, ns * N);
  model_.tau = GiNaC::matrix(n, 1);
  for (int k = 0; k < N; ++k) {
    for (unsigned i = 0; i < nt; ++i) {
      for (unsigned j = 0; j < nt; ++j)
        if (!template_M_(i, j).is_zero()) model_.M(global(i, k), global(j, k)) = template_M_(i, j).subs(maps[k]);
      model_.tau(global(i, k), 0) = template_tau_(i, 0).subs(maps[k]);
    }
    for (unsigned row = 0; row < p; ++row) {
      for (unsigned j = 0; j < ns; ++j)
        model_.constraint_s(k * p + row, k * ns + j) = template_A_(row, j).subs(maps[k]);
      model_.constraint_where.push_back(constraint_where_[row]);
    }
    model_.V += template_V_.subs(maps[k]);
  }
}

}  // namespace model_building

}  // namespace pcdgen
