#include "emit/function_body.hpp"

#include "emit/cse.hpp"

namespace pcdgen {

std::string FunctionBody::render() const {
  std::vector<GiNaC::ex> values;
  for (const auto& o : outputs) values.push_back(o.value);
  const CseResult cse = eliminate_common_subexpressions(values, "t");
  CppNames names = fixed_names;
  std::string code;
  auto used = [&](const GiNaC::ex& s) {
    for (const auto& t : cse.temporaries)
      if (t.value.has(s)) return true;
    for (const auto& v : cse.outputs)
      if (v.has(s)) return true;
    return false;
  };
  for (const auto& in : inputs) {
    names[in.symbol] = in.local;
    if (used(in.symbol)) code += indent + "const double " + in.local + " = " + in.source + ";\n";
  }
  for (std::size_t i = 0; i < cse.temporaries.size(); ++i) {
    // Spec names reach C++ only with a prefix ending in '_' (emit/mangle.hpp): t0, t1, ... cannot clash.
    const std::string name = "t" + std::to_string(i);
    names[cse.temporaries[i].name] = name;
  }
  for (std::size_t i = 0; i < cse.temporaries.size(); ++i)
    code += indent + "const double " + names[cse.temporaries[i].name] + " = " +
            cpp_expression(cse.temporaries[i].value, names) + ";\n";
  for (const auto& z : zero_first) code += indent + z + ".setZero();\n";
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const std::string value = cpp_expression(cse.outputs[i], names);
    if (outputs[i].target == "return")
      code += indent + "return " + value + ";\n";
    else
      code += indent + outputs[i].target + " = " + value + ";\n";
  }
  return code;
}

}  // namespace pcdgen
