// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// One CSV row per control sample. Columns: t; coordinates and velocities under the report's
// names; nu_s<i>; phi_s, kappa_s, V_s; sigma; us<i>, ur<i>; tau_<coordinate>; the applied inputs
// under their spec names; the commanded inputs u_cmd_<input>; each input's joint velocity
// omega_<input> (the entry of Bᵀq̇). Commands are held (zero-order hold) over the sample that starts
// at the row; the applied input is the one at the row's time (with a lag or a speed-dependent
// limit it changes within the sample). New columns go at the end, so existing readers keep working.
// Numbers are the shortest decimals that read back to the same double (std::to_chars), so a
// reader recovers every logged value bit for bit; no allocation, no locale.
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <charconv>
#include <cstdio>

namespace pcdgen {

template <class Model>
class CsvLogger {
 public:
  // `progress`: where the run's progress goes (a terminal's standard error), or nowhere.
  explicit CsvLogger(std::FILE* out, std::FILE* progress = nullptr) : out_(out), progress_(progress) {}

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
    number(r.t, "");
    for (int i = 0; i < Model::n; ++i) number(r.q(i));
    for (int i = 0; i < Model::n; ++i) number(r.dq(i));
    for (int i = 0; i < Model::nu; ++i) number(r.v(i));
    number(r.m.phi_s), number(r.m.kappa_s), number(r.m.V_s);
    std::fprintf(out_, ",%d", r.sigma);
    for (int i = 0; i < Model::nu; ++i) number(r.c.us(i));
    for (int i = 0; i < Model::nr; ++i) number(r.c.ur(i));
    for (int i = 0; i < Model::n; ++i) number(r.tau(i));
    for (int i = 0; i < Model::ni; ++i) number(r.c.u(i));
    for (int i = 0; i < Model::ni; ++i) number(r.u_cmd(i));
    for (int i = 0; i < Model::ni; ++i) number(r.omega(i));
    std::fputc('\n', out_);
  }

  // One line rewritten in place (simulation.hpp's LogsProgress), ended by progress_end().
  void progress(const char* system, double t, double t_final, int percent) const {
    if (progress_) std::fprintf(progress_, "\r  %s: t = %.2f / %.2f s (%d%%)", system, t, t_final, percent);
  }
  void progress_end() const {
    if (progress_) std::fputc('\n', progress_);
  }

 private:
  // `separator` then x, shortest round trip ("0.1", "-2.5e-07", "inf", "nan").
  void number(double x, const char* separator = ",") const {
    char text[32];  // the longest shortest form of a double is 24 characters
    const auto written = std::to_chars(text, text + sizeof text, x);
    std::fputs(separator, out_);
    std::fwrite(text, 1, static_cast<std::size_t>(written.ptr - text), out_);
  }

  std::FILE* out_;
  std::FILE* progress_;
};

}  // namespace pcdgen
