#pragma once
// GiNaC expression -> C++ double arithmetic. Integer powers become multiplications (or a
// division), x^(1/2) becomes std::sqrt, rationals become exact double literals; symbols are
// printed through a name table built by the emitter, so no spec text reaches C++ unchecked.
#include <ginac/ginac.h>

#include <map>
#include <string>

namespace pcdgen {

using CppNames = std::map<GiNaC::ex, std::string, GiNaC::ex_is_less>;

// Throws std::runtime_error for a symbol with no C++ name, or a function we cannot emit.
std::string cpp_expression(const GiNaC::ex& e, const CppNames& names);

// A double literal that round-trips exactly ("0.5", "2.0", "0.10000000000000001").
std::string cpp_double(double v);

}  // namespace pcdgen
