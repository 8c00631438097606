#pragma once
// Spec expression text -> GiNaC expression, with exact arithmetic and precise error columns.
// A small recursive-descent parser of our own (rather than GiNaC's reader) so that every error
// names the column of the offending token, decimals become exact rationals (0.1 = 1/10, so zero
// tests stay exact), and only whitelisted functions and declared symbols are accepted.
#include <ginac/ginac.h>

#include <functional>
#include <map>
#include <string>

#include "spec/spec.hpp"

namespace pcdgen {

struct SymbolTable {
  std::map<std::string, GiNaC::ex> symbols;
  // Optional: explains why an unknown name is unknown (e.g. "velocity of no coordinate").
  std::function<std::string(const std::string&)> explain_unknown;
};

// Grammar: sums, products, '/', '^' or '**' (right-associative), unary +/-, parentheses,
// numbers (integer, decimal, exponent), the constant pi and sin cos tan exp log sqrt.
// Throws SpecError at the offending column.
GiNaC::ex parse_expression(const ExprText& text, const SymbolTable& table);

}  // namespace pcdgen
