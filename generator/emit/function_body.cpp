#include "emit/function_body.hpp"

#include "emit/cse.hpp"

namespace pcdgen {

std::string FunctionBody::render() const {
  std::vector<GiNaC::ex> values;
  for (const auto& o : outputs) values.push_back(o.value);
  const CseResult cse = eliminate_common_subexpressions(values, temporary_prefix);
  CppNames names = fixed_names;
  auto used = [&](const GiNaC::ex& s) {
    for (const auto& t : cse.temporaries)
      if (t.value.has(s)) return true;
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
    return at + "const double " + names[cse.temporaries[i].name] + " = " +
           cpp_expression(cse.temporaries[i].value, names) + ";\n";
  };
  std::string code;
  if (!loop.empty()) {
    for (std::size_t i = 0; i < cse.temporaries.size(); ++i)
      if (!inside[i]) code += temporary(i, indent);
    for (const auto& z : zero_first) code += indent + z + ".setZero();\n";
    code += indent + loop + " {\n";
  }
  const std::string at = loop.empty() ? indent : indent + "  ";
  for (const auto& in : inputs) {
    names[in.symbol] = in.local;
    if (used(in.symbol)) code += at + "const double " + in.local + " = " + in.source + ";\n";
  }
  for (std::size_t i = 0; i < cse.temporaries.size(); ++i)
    if (inside[i]) code += temporary(i, at);
  if (loop.empty())
    for (const auto& z : zero_first) code += indent + z + ".setZero();\n";
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const std::string value = cpp_expression(cse.outputs[i], names);
    if (outputs[i].target == "return")
      code += at + "return " + value + ";\n";
    else
      code += at + outputs[i].target + " = " + value + ";\n";
    const auto observer = observers.find(outputs[i].target.substr(0, outputs[i].target.find_first_of("([")));
    if (observer != observers.end()) code += at + observer->second + "(" + outputs[i].target + ");\n";
  }
  if (!loop.empty()) code += indent + "}\n";
  return code;
}

}  // namespace pcdgen
