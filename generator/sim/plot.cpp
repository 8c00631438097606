#include "sim/plot.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <string>

#include "io/atomic_file.hpp"
#include "io/subprocess.hpp"
#include "io/text.hpp"
#include "sim/decimation.hpp"
#include "sim/progress.hpp"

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

// The data file is ARG1 in the script (see plot.hpp).
constexpr const char* kData = "ARG1";

// gnuplot column numbers are 1-based; the CSV is t, q..., so coordinate i is column i + 2.
std::string series(const std::vector<std::string>& names, unsigned first_column) {
  std::string out;
  for (unsigned i = 0; i < names.size(); ++i)
    out += fmt::format("{}{} using 1:{} with lines lw 2 title {}", i ? ", " : "", kData, first_column + i,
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

// The key of a panel with `entries` curves: outside it, to its right, where it cannot cover a
// curve (inside, a formation's eight inputs, or four headings that settle at the top, did).
std::string key_for(std::size_t entries) {
  return fmt::format("set key outside right top vertical font ',{}' spacing 0.9\n", entries <= 4 ? 10 : 9);
}

// A file name gnuplot cannot mistake for a command, a pipe, standard input or a datablock.
std::string plain_file_name(const std::string& path) { return !path.empty() && path[0] == '/' ? path : "./" + path; }

// The end of gnuplot's output, on one line, for a warning.
std::string last_lines(const std::string& output) {
  std::string text = output;
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  if (text.size() > 300) text = "…" + text.substr(text.size() - 300);
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 32) c = c == '\n' ? '|' : ' ';
  return text;
}

}  // namespace

std::string gnuplot_script(const PlotRequest& r) {
  const auto pairs = planar_pairs(r.s_names);
  const unsigned s0 = 2, r0 = 2 + static_cast<unsigned>(r.s_names.size());
  std::string script;
  const bool inputs = !r.input_names.empty();
  script += fmt::format("set terminal pngcairo size 1400,{} font ',11'\n", inputs ? 1450 : 1000);
  script += "set output ARG2\n";
  script += "set termoption noenhanced\nset datafile separator ','\nset key autotitle columnhead\nset grid\n";
  if (r.stride > 1)  // the figure says what it shows
    script += fmt::format(
        "set label 100 'plotted: the min and max of every {} samples, so no extreme is dropped' "
        "at screen 0.005,0.99 font ',9'\n",
        r.stride);
  script += fmt::format("set multiplot layout {},2 title ARG3\n", inputs ? 3 : 2);
  const std::string stop =
      r.t_stop >= 0 ? fmt::format("set arrow 1 from {0},graph 0 to {0},graph 1 nohead dt 2 lc 'gray'\n", r.t_stop)
                    : std::string("unset arrow 1\n");
  script += stop + "set xlabel 't [s]'\nset ylabel 's'\nset title 'constrained coordinates s'\n";
  script += key_for(r.s_names.size()) + "plot " + series(r.s_names, s0) + "\n";
  script += "set ylabel 'r'\nset title 'shape coordinates r'\n";
  script += key_for(r.r_names.size()) + "plot " + series(r.r_names, r0) + "\n";
  script += key_for(1);
  script += "set ylabel 'log10 phi_s'\nset title 'navigation potential (log scale)'\n";
  script += fmt::format("plot {} using 1:(log10(column('phi_s'))) with lines lw 2 title 'log10 phi_s'\n", kData);
  script += "unset arrow 1\n";
  if (!pairs.empty()) {
    // Equal axes make the x axis short for a tall path, and level labels of its ticks ran into
    // one another: turned by 60°, each takes a fraction of its width along the axis.
    script += "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset title 'planar path'\nset size ratio -1\n";
    script += "set xtics rotate by 60 right autofreq\nset format x '%.3g'\nset mxtics\n";
    script += key_for(pairs.size()) + "plot ";
    for (std::size_t k = 0; k < pairs.size(); ++k)
      script += fmt::format("{}{} using {}:{} with lines lw 2 title {}", k ? ", " : "", kData, s0 + pairs[k].first,
                            s0 + pairs[k].second, quoted(r.s_names[pairs[k].first] + "," + r.s_names[pairs[k].second]));
    script += "\nset size noratio\nset xtics norotate\nset format x '% h'\n";
  } else {
    script += "set xlabel 't [s]'\nset ylabel 'V_s'\nset title 'V_s = kappa_s + phi_s (eq. 21)'\n";
    script += fmt::format("plot {} using 1:(column('V_s')) with lines lw 2 title 'V_s'\n", kData);
  }
  if (inputs) {
    // Commanded (dashed) and applied (solid) inputs in one colour per input, then the joint
    // velocities the torque–speed limits act on. Columns are found by their CSV header names; one
    // key entry per input (its colour), so a formation's key stays half as long.
    script += "set xlabel 't [s]'\nset ylabel 'u'\nset title 'inputs: commanded (dashed), applied (solid)'\n";
    script += key_for(r.input_names.size()) + "plot ";
    for (std::size_t i = 0; i < r.input_names.size(); ++i) {
      const std::string& u = r.input_names[i];
      script += fmt::format(
          "{0}{1} using 1:(column({2})) with lines lw 1 dt 2 lc {4} notitle, "
          "{1} using 1:(column({3})) with lines lw 2 lc {4} title {3}",
          i ? ", " : "", kData, quoted("u_cmd_" + u), quoted(u), i + 1);
    }
    script += "\nset ylabel 'omega'\nset title 'joint velocity of each input (B^T dq)'\n";
    script += key_for(r.input_names.size()) + "plot ";
    for (std::size_t i = 0; i < r.input_names.size(); ++i)
      script += fmt::format("{}{} using 1:(column({})) with lines lw 2 lc {} title {}", i ? ", " : "", kData,
                            quoted("omega_" + r.input_names[i]), i + 1, quoted(r.input_names[i]));
    script += "\n";
  }
  script += "unset multiplot\n";
  return script;
}

std::vector<std::string> gnuplot_arguments(const PlotRequest& r, const std::string& script_path) {
  return {"-c", plain_file_name(script_path), plain_file_name(r.csv), plain_file_name(r.png), r.title};
}

bool run_gnuplot(const PlotRequest& asked, const std::string& work_directory, std::string& error) {
  const Progress progress("plotting", !asked.progress);
  PlotRequest request = asked;
  if (const std::optional<std::string> csv = read_file(asked.csv)) {
    try {
      std::string decimated = min_max_decimated_csv(*csv, kPlotBuckets, request.stride);
      if (request.stride > 1) {
        request.csv = work_directory + "/plot.csv";
        write_file_atomically(request.csv, decimated);
      }
    } catch (const std::runtime_error& e) {  // a CSV that is not the simulator's: not plotted
      error = e.what();
      return false;
    }
  }
  const std::string script = work_directory + "/plot.gp";
  write_file_atomically(script, gnuplot_script(request));
  std::vector<std::string> argv = {"gnuplot"};
  for (auto& a : gnuplot_arguments(request, script)) argv.push_back(a);
  SubprocessOptions options;
  options.limits = {600, 0};  // a long run's CSV takes a while; a hung gnuplot does not hang pcdgen
  options.err = {ChildStream::capture};
  const SubprocessResult r = run_process(argv, "", options);
  struct stat st {};
  if (!r.started)
    error = r.error.find("No such file") != std::string::npos ? "gnuplot is not installed" : r.error;
  else if (r.exit_code != 0)
    error = "gnuplot failed (" + (r.exit_code >= 0 ? "exit " + std::to_string(r.exit_code) : r.error) +
            "): " + last_lines(r.output);
  else if (::stat(request.png.c_str(), &st) != 0 || st.st_size == 0)
    error = "gnuplot wrote no image: " + last_lines(r.output);
  else
    return true;
  return false;
}

}  // namespace pcdgen
