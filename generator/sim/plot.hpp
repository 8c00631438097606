#pragma once
// A gnuplot script for a simulation CSV, in the style of the paper's Figs. 5, 7, 9, 10: s and r
// against time, log10 ϕs, the planar path of wheeled robots, and the commanded and applied inputs.
#include <string>
#include <vector>

namespace pcdgen {

struct PlotRequest {
  std::string csv, png, title;
  std::vector<std::string> s_names, r_names;
  double t_stop = -1;                    // a vertical marker where the stopping criterion fired
  std::vector<std::string> input_names;  // commanded and applied inputs panel (empty: none)
};

std::string gnuplot_script(const PlotRequest& request);

// Runs gnuplot on the script; returns false (and says why in `error`) if gnuplot is missing or fails.
bool run_gnuplot(const std::string& script, std::string& error);

}  // namespace pcdgen
