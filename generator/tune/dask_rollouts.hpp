#pragma once
// A candidate's rollouts on a Dask cluster (`pcdgen tune --dask`, `--scheduler ADDRESS`): the
// compiled simulator's Monte Carlo mode, as tune/rollouts runs it on this machine, in blocks of
// contiguous seeds that Dask workers run. The cluster is held by one helper process for the whole
// search (python3 -m pcdgen._tune_dask, generator/python/pcdgen/_tune_dask.py), which makes its
// client as `pcdgen robustness` does (_study_cluster: a private TLS LocalCluster, or a checked
// scheduler address); pcdgen talks to it over a Unix socket in its private (0700) work directory.
//
// The workers run this machine's simulator binary (copied to them with its SHA-256, checked
// there), so they must be able to execute it: the same architecture and system libraries. Each
// run depends on its seed alone and the blocks come back in seed order, so the outputs are the
// same as on this machine, for any number of workers.
#include <atomic>
#include <exception>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "io/subprocess.hpp"

namespace pcdgen {

struct DaskSettings {
  std::string scheduler;  // empty: a private LocalCluster of `workers` processes
  int workers = 1;
};

class DaskRollouts {
 public:
  // Starts the helper and waits until its cluster is up. Throws std::runtime_error with the
  // helper's message (an address refused, a cluster that does not start, no Python with Dask).
  DaskRollouts(const DaskSettings& settings, int executable_fd, const std::string& work_directory);
  ~DaskRollouts();
  DaskRollouts(const DaskRollouts&) = delete;
  DaskRollouts& operator=(const DaskRollouts&) = delete;

  // The simulator's Monte Carlo JSON texts for seeds first … first + runs − 1, in seed order.
  std::vector<std::string> run(const std::vector<std::string>& arguments, unsigned first, int runs);

 private:
  // The helper's thread's results, shared with it: a helper that does not start in time is left
  // to end with pcdgen (its parent-death signal), its thread detached.
  struct Helper {
    std::atomic<bool> done{false};
    SubprocessResult result;
    std::exception_ptr error;
    std::string failure() const;
  };

  std::string request(const std::string& line);  // one connection: a JSON line out, one back

  std::string socket_path_;
  std::shared_ptr<Helper> helper_ = std::make_shared<Helper>();
  std::thread thread_;
};

}  // namespace pcdgen
