#include "sim/run_viewer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <tuple>

#include "emit/template_renderer.hpp"
#include "sim/decimation.hpp"

namespace pcdgen {
namespace {

using Json = nlohmann::json;

// One logged series decimated to frames: the frame rows' values, and each frame's bucket min and
// max (only when a frame stands for more than one row).
struct Series {
  std::size_t column = 0;
  std::vector<double> value, lo, hi;
};

Json numbers(const std::vector<double>& v) {
  Json out = Json::array();
  for (double x : v) out.push_back(std::isfinite(x) ? Json(x) : Json(nullptr));
  return out;
}

void add_series(Json& target, const std::string& key, const Series& s, bool envelopes) {
  target[key] = numbers(s.value);
  if (envelopes) {
    target[key + "_lo"] = numbers(s.lo);
    target[key + "_hi"] = numbers(s.hi);
  }
}

std::size_t column_of(const std::map<std::string, std::size_t>& columns, const std::string& name) {
  const auto it = columns.find(name);
  if (it == columns.end()) throw std::runtime_error("the simulation CSV has no column '" + name + "'");
  return it->second;
}

}  // namespace

std::vector<PlanarPose> planar_poses(const std::vector<std::string>& coordinates) {
  std::vector<PlanarPose> out;
  const auto find = [&](const std::string& name) -> long {
    for (std::size_t i = 0; i < coordinates.size(); ++i)
      if (coordinates[i] == name) return static_cast<long>(i);
    return -1;
  };
  for (std::size_t i = 0; i < coordinates.size(); ++i) {
    if (coordinates[i].empty() || coordinates[i][0] != 'x') continue;
    const std::string k = coordinates[i].substr(1);
    const long y = find("y" + k);
    if (y < 0) continue;
    out.push_back({i, static_cast<std::size_t>(y), find("theta" + k), k.empty() ? "robot" : "robot " + k});
  }
  return out;
}

std::string script_safe_json(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<')
      out += "\\u003c";
    else if (c == '>')
      out += "\\u003e";
    else if (c == '&')
      out += "\\u0026";
    else
      out += c;
  }
  return out;
}

std::string run_viewer_html(const RunViewerRequest& r, std::string_view csv) {
  const CsvShape shape = csv_shape(csv);
  if (shape.rows == 0) throw std::runtime_error("the simulation CSV has no rows");
  std::map<std::string, std::size_t> columns;
  for (std::size_t i = 0; i < shape.header.size(); ++i) columns.emplace(shape.header[i], i);

  std::vector<std::string> coordinates = r.s_names;
  coordinates.insert(coordinates.end(), r.r_names.begin(), r.r_names.end());
  // Every series the page draws, by column: t, the coordinates, ϕs, the inputs.
  std::vector<Series> series;
  const auto track = [&](const std::string& name) {
    series.push_back({column_of(columns, name), {}, {}, {}});
    return series.size() - 1;
  };
  const std::size_t t_series = track("t"), phi_series = track("phi_s");
  std::vector<std::size_t> coordinate_series, applied_series, commanded_series;
  for (const auto& c : coordinates) coordinate_series.push_back(track(c));
  for (const auto& u : r.input_names) {
    applied_series.push_back(track(u));
    commanded_series.push_back(track("u_cmd_" + u));
  }
  const std::size_t sigma_column = column_of(columns, "sigma");

  const std::vector<std::size_t> frames = frame_rows(shape.rows, r.max_frames);
  const std::size_t stride = decimation_stride(shape.rows, r.max_frames);
  std::vector<double> switches;
  std::size_t next_frame = 0;
  double sigma = std::numeric_limits<double>::quiet_NaN();
  for_each_csv_row(csv, shape.header.size(), [&](std::size_t index, const std::vector<double>& v) {
    if (index > 0 && v[sigma_column] != sigma) switches.push_back(v[series[t_series].column]);
    sigma = v[sigma_column];
    const bool starts = next_frame < frames.size() && frames[next_frame] == index;
    for (Series& s : series) {
      const double x = v[s.column];
      if (starts) {
        s.value.push_back(x);
        s.lo.push_back(x);
        s.hi.push_back(x);
      } else {  // within the current frame's bucket
        s.lo.back() = std::fmin(s.lo.back(), x);
        s.hi.back() = std::fmax(s.hi.back(), x);
      }
    }
    if (starts) ++next_frame;
  });

  Json run;
  run["system"] = r.system;
  run["description"] = r.description;
  run["controller"] = r.controller_title;
  run["rows"] = shape.rows;
  run["stride"] = stride;
  run["frames"] = frames.size();
  run["decimation"] = stride == 1
                          ? fmt::format("All {} logged samples are shown.", shape.rows)
                          : fmt::format(
                                "{} logged samples shown as {} frames: every {}th sample and the last; the plots' "
                                "vertical bars span the min and max of the samples each frame stands for.",
                                shape.rows, frames.size(), stride);
  const bool envelopes = stride > 1;
  run["t"] = numbers(series[t_series].value);
  add_series(run, "phi_s", series[phi_series], envelopes);
  run["switches"] = switches;
  run["t_stop"] = r.t_stop >= 0 ? Json(r.t_stop) : Json(nullptr);
  run["robots"] = Json::array();
  for (const PlanarPose& p : planar_poses(coordinates)) {
    Json robot;
    robot["name"] = p.name + " (" + coordinates[p.x] + ", " + coordinates[p.y] +
                    (p.heading >= 0 ? ", " + coordinates[static_cast<std::size_t>(p.heading)] : std::string()) + ")";
    robot["x"] = numbers(series[coordinate_series[p.x]].value);
    robot["y"] = numbers(series[coordinate_series[p.y]].value);
    robot["heading"] =
        p.heading >= 0 ? numbers(series[coordinate_series[static_cast<std::size_t>(p.heading)]].value) : Json(nullptr);
    run["robots"].push_back(robot);
  }
  run["inputs"] = Json::array();
  for (std::size_t i = 0; i < r.input_names.size(); ++i) {
    Json u;
    u["name"] = r.input_names[i];
    add_series(u, "applied", series[applied_series[i]], envelopes);
    add_series(u, "commanded", series[commanded_series[i]], envelopes);
    run["inputs"].push_back(u);
  }
  run["coordinates"] = Json::array();
  for (const auto& [title, first, count] : {std::tuple{"constrained coordinates s", std::size_t{0}, r.s_names.size()},
                                            std::tuple{"shape coordinates r", r.s_names.size(), r.r_names.size()}}) {
    Json group;
    group["title"] = title;
    group["series"] = Json::array();
    for (std::size_t i = first; i < first + count; ++i) {
      Json s;
      s["name"] = coordinates[i];
      add_series(s, "v", series[coordinate_series[i]], envelopes);
      group["series"].push_back(s);
    }
    run["coordinates"].push_back(group);
  }
  kainjow::mustache::data data;
  data.set("run_data", script_safe_json(run.dump(-1, ' ', true, Json::error_handler_t::replace)));
  return render_template("run_viewer.html.mustache", data, {"run_data"});
}

}  // namespace pcdgen
