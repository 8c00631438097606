#pragma once
// A candidate's closed loops: the compiled simulator (compiled once, sim/simulator_cache) runs its
// Monte Carlo mode over seeds first … first + runs − 1, split into `workers` contiguous blocks run
// at the same time. Each run depends on its seed alone (initial state in the box, plant parameters
// and noise), and the blocks are put back in seed order, so the result is the same for any number
// of workers.
#include <string>
#include <vector>

#include "io/unique_fd.hpp"

namespace pcdgen {

struct RunOutcome {
  unsigned seed = 0;
  bool stopped = false;
  double t_stop = -1, peak_u_cmd = 0, limited_fraction = 0, error_s_final = 0, phi_s_final = 0;
  // Where the spec has a traction block: the fraction of the run's samples at which some contact
  // needed more than μN, and the largest |F|/(μN) (infinite where a contact's N ≤ 0).
  bool traction = false;
  double traction_fraction = 0, traction_peak_ratio = 0;
};

struct Rollouts {
  std::vector<RunOutcome> runs;  // in seed order
  double t_final = 0;            // what a failure to stop counts as
  double stop_phi = 0;           // the stop level the simulator used (its success rule)
  bool has_traction() const;     // the runs report traction (the spec has a traction block)
};

class DaskRollouts;

struct RolloutSettings {
  int executable_fd = -1;              // the checked simulator (SimulatorBuild::executable)
  std::string binary;                  // its path, argv[0] and for messages
  std::string work_directory;          // private: the simulator's JSON files
  std::vector<std::string> arguments;  // common to every run (controller, t-final, box, realism)
  int workers = 1;
  DaskRollouts* dask = nullptr;  // set: the blocks run on Dask (tune/dask_rollouts.hpp), not here
};

// Throws std::runtime_error when the simulator fails or writes something unreadable.
Rollouts roll_out(const RolloutSettings& settings, const std::vector<std::string>& candidate_arguments,
                  unsigned first_seed, int runs);

}  // namespace pcdgen
