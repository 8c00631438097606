#include "sim/plot.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "io/atomic_file.hpp"

namespace pcdgen {
namespace {

// gnuplot column numbers are 1-based; the CSV is t, q..., so coordinate i is column i + 2.
std::string series(const std::vector<std::string>& names, unsigned first_column, const std::string& csv) {
  std::string out;
  for (unsigned i = 0; i < names.size(); ++i)
    out += fmt::format("{}'{}' using 1:{} with lines lw 2 title '{}'", i ? ", " : "", csv, first_column + i, names[i]);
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
  script += "set terminal pngcairo size 1400,1000 font ',11'\n";
  script += fmt::format("set output '{}'\n", r.png);
  script += "set termoption noenhanced\nset datafile separator ','\nset key autotitle columnhead\nset grid\n";
  script += fmt::format("set multiplot layout 2,2 title '{}'\n", r.title);
  const std::string stop =
      r.t_stop >= 0 ? fmt::format("set arrow 1 from {0},graph 0 to {0},graph 1 nohead dt 2 lc 'gray'\n", r.t_stop)
                    : std::string("unset arrow 1\n");
  script += stop + "set xlabel 't [s]'\nset ylabel 's'\nset title 'constrained coordinates s'\n";
  script += "plot " + series(r.s_names, s0, r.csv) + "\n";
  script += "set ylabel 'r'\nset title 'shape coordinates r'\n";
  script += "plot " + series(r.r_names, r0, r.csv) + "\n";
  script += "set ylabel 'log10 phi_s'\nset title 'navigation potential (log scale)'\n";
  script += fmt::format("plot '{}' using 1:(log10(column('phi_s'))) with lines lw 2 title 'log10 phi_s'\n", r.csv);
  script += "unset arrow 1\n";
  if (!pairs.empty()) {
    script += "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset title 'planar path'\nset size ratio -1\nplot ";
    for (std::size_t k = 0; k < pairs.size(); ++k)
      script += fmt::format("{}'{}' using {}:{} with lines lw 2 title '{}'", k ? ", " : "", r.csv, s0 + pairs[k].first,
                            s0 + pairs[k].second, r.s_names[pairs[k].first] + "," + r.s_names[pairs[k].second]);
    script += "\nset size noratio\n";
  } else {
    script += "set xlabel 't [s]'\nset ylabel 'V_s'\nset title 'V_s = kappa_s + phi_s (eq. 21)'\n";
    script += fmt::format("plot '{}' using 1:(column('V_s')) with lines lw 2 title 'V_s'\n", r.csv);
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
