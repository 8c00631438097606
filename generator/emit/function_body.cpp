#include "emit/function_body.hpp"

#include <map>

#include "emit/cse.hpp"

namespace pcdgen {

std::string FunctionBody::render() const {
  std::vector<GiNaC::ex> values;
  for (const auto& o : outputs) values.push_back(o.value);
  const CseResult cse = eliminate_common_subexpressions(values, temporary_prefix);
  // A temporary nothing reads is left out (it would be an unused variable): two nodes that differ
  // only until their children are rewritten can leave one alias of the other behind.
  std::vector<bool> read(cse.temporaries.size(), false);
  {
    std::map<GiNaC::ex, std::size_t, GiNaC::ex_is_less> index;
    for (std::size_t i = 0; i < cse.temporaries.size(); ++i) index[cse.temporaries[i].name] = i;
    const auto mark = [&](const GiNaC::ex& e) {
      for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
        if (GiNaC::is_a<GiNaC::symbol>(*it))
          if (const auto found = index.find(*it); found != index.end()) read[found->second] = true;
    };
    for (const auto& v : cse.outputs) mark(v);
    for (std::size_t i = cse.temporaries.size(); i-- > 0;)
      if (read[i]) mark(cse.temporaries[i].value);
  }
  CppNames names;
  for (const auto& [symbol, name] : fixed_names) names[symbol] = name.text();
  auto used = [&](const GiNaC::ex& s) {
    for (std::size_t i = 0; i < cse.temporaries.size(); ++i)
      if (read[i] && cse.temporaries[i].value.has(s)) return true;
    for (const auto& v : cse.outputs)
      if (v.has(s)) return true;
    return false;
  };
  // Spec names reach C++ only with a prefix ending in '_' (emit/mangle.hpp): t0, t1, ... cannot clash.
  for (std::size_t i = 0; i < cse.temporaries.size(); ++i)
    names[cse.temporaries[i].name] = temporary_prefix + std::to_string(i);
  // Which temporaries vary with the loop: those over an input, a loop-variant name or a varying
  // temporary (the temporaries come in dependency order). Without a loop, all of them.
  std::vector<GiNaC::ex> varying;
  for (const auto& in : inputs) varying.push_back(in.symbol);
  varying.insert(varying.end(), loop_variant.begin(), loop_variant.end());
  std::vector<bool> inside(cse.temporaries.size(), true);
  if (!loop.empty())
    for (std::size_t i = 0; i < cse.temporaries.size(); ++i) {
      bool v = false;
      for (const auto& s : varying) v = v || cse.temporaries[i].value.has(s);
      inside[i] = v;
      if (v) varying.push_back(cse.temporaries[i].name);
    }
  auto temporary = [&](std::size_t i, const std::string& at) {
    if (!read[i]) return std::string();
    return at + "const double " + names[cse.temporaries[i].name] + " = " +
           cpp_expression(cse.temporaries[i].value, names) + ";\n";
  };
  // An output of the loop whose value varies with nothing in it (a determinant's bound of the
  // parameters alone, written once per agent) is computed once, before the loop, into a
  // temporary numbered after the CSE's. A number, a name or a multiple of one is written as it is.
  const auto trivial = [](const GiNaC::ex& value) {
    const auto atom = [](const GiNaC::ex& e) {
      return GiNaC::is_a<GiNaC::numeric>(e) || GiNaC::is_a<GiNaC::symbol>(e);
    };
    return atom(value) ||
           (GiNaC::is_a<GiNaC::mul>(value) && value.nops() == 2 && atom(value.op(0)) && atom(value.op(1)));
  };
  std::vector<std::string> hoisted(outputs.size());
  std::string code;
  if (!loop.empty()) {
    for (std::size_t i = 0; i < cse.temporaries.size(); ++i)
      if (!inside[i]) code += temporary(i, indent);
    std::map<GiNaC::ex, std::string, GiNaC::ex_is_less> hoisted_as;
    for (std::size_t i = 0; i < outputs.size(); ++i) {
      const GiNaC::ex& value = cse.outputs[i];
      if (trivial(value)) continue;
      bool v = false;
      for (const auto& s : varying) v = v || value.has(s);
      if (v) continue;
      const auto [at, inserted] =
          hoisted_as.emplace(value, temporary_prefix + std::to_string(cse.temporaries.size() + hoisted_as.size()));
      if (inserted) code += indent + "const double " + at->second + " = " + cpp_expression(value, names) + ";\n";
      hoisted[i] = at->second;
    }
    for (const auto& z : zero_first) code += indent + z.text() + ".setZero();\n";
    code += indent + loop + " {\n" + loop_prologue;
  }
  const std::string at = loop.empty() ? indent : indent + "  ";
  for (const auto& in : inputs) {
    names[in.symbol] = in.local;
    if (used(in.symbol)) code += at + "const double " + in.local + " = " + in.source.text() + ";\n";
  }
  for (std::size_t i = 0; i < cse.temporaries.size(); ++i)
    if (inside[i]) code += temporary(i, at);
  if (loop.empty())
    for (const auto& z : zero_first) code += indent + z.text() + ".setZero();\n";
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const std::string value = hoisted[i].empty() ? cpp_expression(cse.outputs[i], names) : hoisted[i];
    const std::optional<Indexed>& target = outputs[i].target;
    if (!target) {
      code += at + "return " + value + ";\n";
      continue;
    }
    const auto observer = observers.find(target->base);
    if (observer != observers.end() && observed_only.count(target->base)) {
      code += at + observer->second + "(" + value + ");\n";
      continue;
    }
    const std::string written = target->text();
    code += at + written + (accumulate ? " += " : " = ") + value + ";\n";
    if (observer != observers.end()) code += at + observer->second + "(" + written + ");\n";
  }
  if (!loop.empty()) code += indent + "}\n";
  return code;
}

}  // namespace pcdgen
