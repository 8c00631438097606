#pragma once
// The Singular side of analysis/zero_set.hpp: the script for a prepared problem (the ideal of all
// maximal minors with S² + C² − 1, its minimal associated primes, and per component its dimension,
// reduced Gröbner basis, the normal form of each variable and, for points, the eliminants), the
// script for a component's real radical, and the reading of Singular's tagged output lines.
#include <map>
#include <string>
#include <vector>

#include "analysis/zero_set_problem.hpp"

namespace pcdgen::zero_set_detail {

std::string script_for(const Prepared& p, int k);
std::string real_radical_script(const Prepared& p, int k, const std::vector<std::string>& generators);
// The minimal associated primes of the ideal of `generators` (polynomials in p's ring variables).
std::string primes_script(const Prepared& p, int k, const std::vector<GiNaC::ex>& generators);

struct RawComponent {
  int dimension = 0;
  std::vector<std::string> generators;
  std::map<std::size_t, std::string> values, eliminants;  // per ring variable index
};

struct RawResult {
  bool done = false;  // Singular printed the end mark of this problem
  std::vector<RawComponent> components;
};

std::map<int, RawResult> parse_output(const std::string& out);

}  // namespace pcdgen::zero_set_detail
