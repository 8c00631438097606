#pragma once
// The run viewer of `pcdgen simulate --html` (docs/cli.md, "Run viewer"): one self-contained HTML
// page (templates/run_viewer.html.mustache, no network) that animates the planar robots with their
// headings and the ϕs level, and plots log10 ϕs with the switching instants, the commanded and
// applied inputs and the coordinates, under a time slider.
//
// Planar poses, by the coordinates' names: each pair x<k>, y<k> (k the same suffix, empty for one
// robot, 1…N for stacked agents) is a robot's position, and theta<k>, when there is one, its
// heading (radians from the x axis). A system without such a pair gets the time plots only.
//
// The run reaches the page as JSON inside a non-executed <script type="application/json"> block,
// with '<', '>' and '&' written as \u escapes, so no text of the spec (names, description) can
// close the block or start markup; the page sets every text through textContent.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace pcdgen {

struct RunViewerRequest {
  std::string system, description, controller_title;
  std::vector<std::string> s_names, r_names, input_names;
  double t_stop = -1;             // when the stopping criterion fired (< 0: never)
  std::size_t max_frames = 2000;  // the decimation rule of sim/decimation.hpp
};

// A robot's planar pose: indices into the coordinates s, r (in that order); heading < 0: none.
struct PlanarPose {
  std::size_t x = 0, y = 0;
  long heading = -1;
  std::string name;
};
std::vector<PlanarPose> planar_poses(const std::vector<std::string>& coordinates);

// The page for the run whose CSV (runtime/pcdgen/csv_logger.hpp) is `csv`. Throws
// std::runtime_error if the CSV lacks a column the page needs.
std::string run_viewer_html(const RunViewerRequest& request, std::string_view csv);

// The run's JSON as it is written into the page: '<', '>', '&' as \u003c, \u003e, \u0026 (valid
// JSON, and never "</script" or "<!--" in the page).
std::string script_safe_json(const std::string& json);

}  // namespace pcdgen
