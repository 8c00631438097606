#pragma once
// Resource limits on what a spec may ask for (docs/spec-format.md, "Limits"). A short spec can
// describe an astronomically large computation (Ih^1000000, 9^9^9, (a+b+c+d+e)^30, a million
// agents); each limit turns that into a located error that names the limit and how to raise it,
// before the work starts. The values are process-wide (set once from the command line).
#include <string>
#include <vector>

namespace pcdgen {

struct SpecLimits {
  long exponent = 64;          // |n| of an integer exponent (and p, q of a rational one)
  long number_exponent = 300;  // decimal exponent of any number: literal or computed
  long number_digits = 40;     // significant digits of a numeric literal
  long angle_multiple = 64;    // |k| in sin(k*x), cos(k*x), tan(k*x)
  long expanded_terms = 2000;  // terms of an expression once expanded (estimated first)
  long nesting = 256;          // nesting depth of an expression
  long agents = 1024;          // agents.count
  long coordinates = 4096;     // coordinates after stacking the agents
  long spec_size = 16;         // MiB of a spec file
};

// The limits in force (defaults until set_limit is called).
SpecLimits& spec_limits();

struct LimitInfo {
  std::string name;  // as in --limit NAME=VALUE
  std::string what;  // what it bounds
  long SpecLimits::*field;
};
const std::vector<LimitInfo>& limit_table();

// "NAME=VALUE" from --limit; throws std::invalid_argument with a message naming the known limits.
void set_limit(const std::string& assignment);

// The text every limit error ends with: "(limit NAME = VALUE; raise it with --limit NAME=N)".
std::string limit_hint(const std::string& name);

// The whole of an input file (`kind`: "spec", "URDF"), read once in bounded pieces: it is also the
// text that is hashed, a pipe can be read only once, and /dev/zero would never end. Throws a
// SpecError at the file for a directory, a file that cannot be opened or read, or one larger than
// the spec-size limit.
std::string read_bounded_file(const std::string& path, const std::string& kind);

}  // namespace pcdgen
