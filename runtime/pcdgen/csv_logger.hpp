// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// One CSV row per control sample. Columns: t; coordinates and velocities under the report's
// names; nu_s<i>; phi_s, kappa_s, V_s; sigma; us<i>, ur<i>; tau_<coordinate>; the applied inputs
// under their spec names; the commanded inputs u_cmd_<input>; each input's joint velocity
// omega_<input> (the entry of Bᵀq̇). Commands are held (zero-order hold) over the sample that starts
// at the row; the applied input is the one at the row's time (with a lag or a speed-dependent
// limit it changes within the sample). New columns go at the end, so existing readers keep working.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <cstdio>

namespace pcdgen {

template <class Model>
class CsvLogger {
 public:
  explicit CsvLogger(std::FILE* out) : out_(out) {}

  void header() const {
    if (!out_) return;
    std::fputs("t", out_);
    for (const char* c : Model::coordinate_names) std::fprintf(out_, ",%s", c);
    for (const char* c : Model::velocity_names) std::fprintf(out_, ",%s", c);
    for (int i = 1; i <= Model::nu; ++i) std::fprintf(out_, ",nu_s%d", i);
    std::fputs(",phi_s,kappa_s,V_s,sigma", out_);
    for (int i = 1; i <= Model::nu; ++i) std::fprintf(out_, ",us%d", i);
    for (int i = 1; i <= Model::nr; ++i) std::fprintf(out_, ",ur%d", i);
    for (const char* c : Model::coordinate_names) std::fprintf(out_, ",tau_%s", c);
    for (const char* c : Model::input_names) std::fprintf(out_, ",%s", c);
    for (const char* c : Model::input_names) std::fprintf(out_, ",u_cmd_%s", c);
    for (const char* c : Model::input_names) std::fprintf(out_, ",omega_%s", c);
    std::fputc('\n', out_);
  }

  template <class Row>
  void row(const Row& r) const {
    if (!out_) return;
    std::fprintf(out_, "%.6f", r.t);
    for (int i = 0; i < Model::n; ++i) std::fprintf(out_, ",%.10g", r.q(i));
    for (int i = 0; i < Model::n; ++i) std::fprintf(out_, ",%.10g", r.dq(i));
    for (int i = 0; i < Model::nu; ++i) std::fprintf(out_, ",%.10g", r.v(i));
    std::fprintf(out_, ",%.10g,%.10g,%.10g,%d", r.m.phi_s, r.m.kappa_s, r.m.V_s, r.sigma);
    for (int i = 0; i < Model::nu; ++i) std::fprintf(out_, ",%.10g", r.c.us(i));
    for (int i = 0; i < Model::nr; ++i) std::fprintf(out_, ",%.10g", r.c.ur(i));
    for (int i = 0; i < Model::n; ++i) std::fprintf(out_, ",%.10g", r.tau(i));
    for (int i = 0; i < Model::ni; ++i) std::fprintf(out_, ",%.10g", r.c.u(i));
    for (int i = 0; i < Model::ni; ++i) std::fprintf(out_, ",%.10g", r.u_cmd(i));
    for (int i = 0; i < Model::ni; ++i) std::fprintf(out_, ",%.10g", r.omega(i));
    std::fputc('\n', out_);
  }

 private:
  std::FILE* out_;
};

}  // namespace pcdgen
