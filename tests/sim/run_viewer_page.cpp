// The run viewer's page for a vertical-coin CSV with the system, description and controller texts
// given on the command line, for tests/python/viewer_test.py: a hostile description goes through
// the same run_viewer_html as `pcdgen simulate --html`, without compiling a simulator for a spec
// whose only change is its description.
//   run_viewer_page CSV OUT SYSTEM DESCRIPTION CONTROLLER
#include <iostream>

#include "io/atomic_file.hpp"
#include "io/text.hpp"
#include "sim/run_viewer.hpp"

int main(int argc, char** argv) {
  if (argc != 6) {
    std::cerr << "usage: run_viewer_page CSV OUT SYSTEM DESCRIPTION CONTROLLER\n";
    return 2;
  }
  const std::optional<std::string> csv = pcdgen::read_file(argv[1]);
  if (!csv) {
    std::cerr << argv[1] << ": cannot read\n";
    return 1;
  }
  pcdgen::RunViewerRequest r;
  r.system = argv[3];
  r.description = argv[4];
  r.controller_title = argv[5];
  r.s_names = {"x", "y", "phi"};
  r.r_names = {"theta"};
  r.input_names = {"u_roll", "u_steer"};
  pcdgen::write_file_atomically(argv[2], pcdgen::run_viewer_html(r, *csv));
  return 0;
}
