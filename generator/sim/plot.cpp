#include "sim/plot.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "io/atomic_file.hpp"

namespace pcdgen {
namespace {

// A gnuplot single-quoted string: inside one only '' is special (it stands for '), so doubling
// quotes makes any text literal; control characters (a newline would end the command) become '?'.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (unsigned char c : text) {
    if (c == '\'')
      out += "''";
    else
      out += c < 32 || c == 127 ? '?' : static_cast<char>(c);
  }
  return out + "'";
}

// gnuplot column numbers are 1-based; the CSV is t, q..., so coordinate i is column i + 2.
std::string series(const std::vector<std::string>& names, unsigned first_column, const std::string& csv) {
  std::string out;
  for (unsigned i = 0; i < names.size(); ++i)
    out += fmt::format("{}{} using 1:{} with lines lw 2 title {}", i ? ", " : "", quoted(csv), first_column + i,
                       quoted(names[i]));
  return out;
}

// Pairs (x_k, y_k) of planar positions: names x/y, or x<k>/y<k> for stacked agents.
std::vector<std::pair<unsigned, unsigned>> planar_pairs(const std::vector<std::string>& s) {
  std::vector<std::pair<unsigned, unsigned>> out;
  for (unsigned i = 0; i < s.size(); ++i) {
    if (s[i].empty() || s[i][0] != 'x') continue;
    const std::string y = "y" + s[i].substr(1);
    for (unsigned j = 0; j < s.size(); ++j)
      if (s[j] == y) out.emplace_back(i, j);
  }
  return out;
}

}  // namespace

std::string gnuplot_script(const PlotRequest& r) {
  const auto pairs = planar_pairs(r.s_names);
  const unsigned s0 = 2, r0 = 2 + static_cast<unsigned>(r.s_names.size());
  std::string script;
  const bool inputs = !r.input_names.empty();
  script += fmt::format("set terminal pngcairo size 1400,{} font ',11'\n", inputs ? 1450 : 1000);
  script += fmt::format("set output {}\n", quoted(r.png));
  script += "set termoption noenhanced\nset datafile separator ','\nset key autotitle columnhead\nset grid\n";
  script += fmt::format("set multiplot layout {},2 title {}\n", inputs ? 3 : 2, quoted(r.title));
  const std::string stop =
      r.t_stop >= 0 ? fmt::format("set arrow 1 from {0},graph 0 to {0},graph 1 nohead dt 2 lc 'gray'\n", r.t_stop)
                    : std::string("unset arrow 1\n");
  script += stop + "set xlabel 't [s]'\nset ylabel 's'\nset title 'constrained coordinates s'\n";
  script += "plot " + series(r.s_names, s0, r.csv) + "\n";
  script += "set ylabel 'r'\nset title 'shape coordinates r'\n";
  script += "plot " + series(r.r_names, r0, r.csv) + "\n";
  script += "set ylabel 'log10 phi_s'\nset title 'navigation potential (log scale)'\n";
  script +=
      fmt::format("plot {} using 1:(log10(column('phi_s'))) with lines lw 2 title 'log10 phi_s'\n", quoted(r.csv));
  script += "unset arrow 1\n";
  if (!pairs.empty()) {
    script += "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset title 'planar path'\nset size ratio -1\nplot ";
    for (std::size_t k = 0; k < pairs.size(); ++k)
      script +=
          fmt::format("{}{} using {}:{} with lines lw 2 title {}", k ? ", " : "", quoted(r.csv), s0 + pairs[k].first,
                      s0 + pairs[k].second, quoted(r.s_names[pairs[k].first] + "," + r.s_names[pairs[k].second]));
    script += "\nset size noratio\n";
  } else {
    script += "set xlabel 't [s]'\nset ylabel 'V_s'\nset title 'V_s = kappa_s + phi_s (eq. 21)'\n";
    script += fmt::format("plot {} using 1:(column('V_s')) with lines lw 2 title 'V_s'\n", quoted(r.csv));
  }
  if (inputs) {
    // Commanded (dashed) and applied (solid) inputs in one colour per input, then the joint
    // velocities the torque–speed limits act on. Columns are found by their CSV header names.
    script += "set xlabel 't [s]'\nset ylabel 'u'\nset title 'inputs: commanded (dashed), applied (solid)'\nplot ";
    for (std::size_t i = 0; i < r.input_names.size(); ++i) {
      const std::string& u = r.input_names[i];
      script += fmt::format(
          "{0}{1} using 1:(column({2})) with lines lw 1 dt 2 lc {4} title {3}, "
          "{1} using 1:(column({5})) with lines lw 2 lc {4} title {6}",
          i ? ", " : "", quoted(r.csv), quoted("u_cmd_" + u), quoted(u + " commanded"), i + 1, quoted(u),
          quoted(u + " applied"));
    }
    script += "\nset ylabel 'omega'\nset title 'joint velocity of each input (B^T dq)'\nplot ";
    for (std::size_t i = 0; i < r.input_names.size(); ++i)
      script += fmt::format("{}{} using 1:(column({})) with lines lw 2 lc {} title {}", i ? ", " : "", quoted(r.csv),
                            quoted("omega_" + r.input_names[i]), i + 1, quoted(r.input_names[i]));
    script += "\n";
  }
  script += "unset multiplot\n";
  return script;
}

bool run_gnuplot(const std::string& script, std::string& error) {
  const std::string path = std::filesystem::temp_directory_path().string() + "/pcdgen-plot-" +
                           std::to_string(std::hash<std::string>{}(script)) + ".gp";
  write_file_atomically(path, script);
  const int code = std::system(("gnuplot '" + path + "' 2>/dev/null").c_str());
  std::filesystem::remove(path);
  if (code != 0) {
    error = std::system("command -v gnuplot >/dev/null 2>&1") == 0 ? "gnuplot failed" : "gnuplot is not installed";
    return false;
  }
  return true;
}

}  // namespace pcdgen
