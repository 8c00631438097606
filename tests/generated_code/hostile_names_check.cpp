// Compiled and run by hostile_names_test.sh against the headers generated from specs/names/: the
// spec's spellings survive in the name arrays and accessors, and the parameters and gains carry
// the spec's values into the generated functions. The C, C++ and POSIX headers a robot program is
// likely to include come first, so their macros are defined when the generated headers are read.
#include <fcntl.h>
#include <pthread.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cfloat>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <pcdgen/simulation.hpp>
#include <string_view>

namespace {

int failures = 0;

void expect(bool ok, std::string_view system, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "%.*s: %s\n", static_cast<int>(system.size()), system.data(), what);
    ++failures;
  }
}

// The spec's names and values through the accessors, and the values reaching the generated
// functions: each spec has M(0, 0) = 2 and ϕs(q0) = 11.25 (its gains sum to 10), written with
// its hostile names.
template <class Model>
void check_model(std::string_view system, std::string_view first_parameter, double first_value,
                 std::string_view first_coordinate) {
  expect(Model::name == system, system, "Model::name is not the spec's system name");
  expect(Model::coordinate_names[0] == first_coordinate, system, "coordinate_names[0] is not the spec's");
  typename Model::Params P;
  typename Model::Gains G;
  const int i = Model::parameter_index(first_parameter);
  expect(i == 0 && Model::parameter_names[0] == first_parameter, system, "parameter_index, parameter_names");
  expect(Model::parameter(P, i) == first_value, system, "parameter(P, i) is not the spec's value");
  expect(Model::parameter_index("no_such_name") == -1, system, "parameter_index of an unknown name");
  expect(Model::gain_count > 0, system, "no scalar gains");
  for (int g = 0; g < Model::gain_count; ++g)
    expect(Model::gain_index(Model::gain_names[g]) == g && Model::gain(G, g) > 0, system, "gain_index, gain");

  pcdgen::Vec<Model::n> q0, dq0;
  Model::initial_state(P, G, q0, dq0);
  pcdgen::Mat<Model::n, Model::n> M;
  Model::inertia(P, q0, M);
  expect(std::abs(M(0, 0) - 2.0) < 1e-12, system, "M(0, 0) is not the spec's 2");
  expect(std::abs(Model::phi_s(P, G, q0) - 11.25) < 1e-12, system, "phi_s(q0) is not the spec's 11.25");
}

}  // namespace

// Written by the script: an #include per generated header, and check_renamed_systems(), which
// checks Model::name of each system generated from Model.yaml under another name.
#include "hostile_systems.inc"

int main() {
  check_model<pcdgen_sys_pcdgen::Model>("pcdgen", "NAN", 0.5, "q");
  check_model<pcdgen_sys_std::Model>("std", "Model", 1.0, "P");
  check_model<pcdgen_sys_Model::Model>("Model", "B", 2.0, "char8_t");
  check_renamed_systems();
  if (failures == 0) std::printf("all names behave as the specs say\n");
  return failures == 0 ? 0 : 1;
}
