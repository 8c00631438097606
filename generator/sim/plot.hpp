#pragma once
// A gnuplot figure for a simulation CSV, in the style of the paper's Figs. 5, 7, 9, 10: s and r
// against time, log10 ϕs, the planar path of wheeled robots, and the commanded and applied inputs.
//
// No path or title is part of the script's text: gnuplot gets them as arguments
// (`gnuplot -c script ARG1 ARG2 ARG3` = data file, PNG, figure title), string variables that
// nothing re-parses, so quotes, newlines, backquotes, `system "…"` or `@` in them are just
// characters. A relative path gets "./" in front, because gnuplot reads a data file named
// "<cmd" as the output of a command, "-" as standard input, and an output named "|cmd" as a pipe
// into one. The names of series (spec identifiers) are quoted by gnuplot's single-quote rules,
// and the terminal is noenhanced, so no text is read as markup.
#include <cstddef>
#include <string>
#include <vector>

namespace pcdgen {

struct PlotRequest {
  std::string csv, png, title;
  std::vector<std::string> s_names, r_names;
  double t_stop = -1;                    // a vertical marker where the stopping criterion fired
  std::vector<std::string> input_names;  // commanded and applied inputs panel (empty: none)
  bool progress = true;                  // a progress line on standard error while gnuplot draws
  std::size_t stride = 1;                // set by run_gnuplot: the CSV's rows per min/max bucket plotted
};

std::string gnuplot_script(const PlotRequest& request);

// gnuplot's command line after the program name: -c SCRIPT DATA PNG TITLE.
std::vector<std::string> gnuplot_arguments(const PlotRequest& request, const std::string& script_path);

// Writes the script into `work_directory` (a private directory) and runs gnuplot on it without a
// shell. Returns true only if gnuplot succeeded and the PNG exists and is not empty; otherwise
// false, with the reason in `error` (not installed, its own error message, timed out, no PNG).
//
// A CSV of more than 2·kPlotBuckets rows is plotted through its min/max decimation
// (sim/decimation.hpp): every extreme stays on the curves, and the figure says so.
bool run_gnuplot(const PlotRequest& request, const std::string& work_directory, std::string& error);

inline constexpr std::size_t kPlotBuckets = 2000;

}  // namespace pcdgen
