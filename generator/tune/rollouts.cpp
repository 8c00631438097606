#include "tune/rollouts.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <nlohmann/json.hpp>
#include <thread>

#include "io/subprocess.hpp"
#include "io/text.hpp"
#include "tune/dask_rollouts.hpp"

namespace pcdgen {

namespace {

struct RolloutBlock {
  unsigned first = 0;
  int runs = 0;
  std::string json;
  SubprocessResult result;
  std::exception_ptr error;
};

double json_number(const nlohmann::json& v, double otherwise) { return v.is_number() ? v.get<double>() : otherwise; }

// One block's Monte Carlo JSON (the simulator's --json) appended to `out`.
void append_block(const std::string& text, Rollouts& out) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("the simulator wrote an unreadable Monte Carlo summary: " + std::string(e.what()));
  }
  try {
    out.t_final = j.at("t_final").get<double>();
    out.stop_phi = j.at("success_rule").at("phi_s_final_at_most").get<double>();
    for (const nlohmann::json& r : j.at("runs")) {
      RunOutcome o;
      o.seed = r.at("seed").get<unsigned>();
      o.stopped = r.at("stopped").get<bool>();
      o.t_stop = json_number(r.at("t_stop"), -1);
      o.peak_u_cmd = json_number(r.at("peak_u_cmd"), 0);
      o.limited_fraction = json_number(r.at("limited_fraction"), 1);
      o.error_s_final = json_number(r.at("error_s_final"), -1);
      o.phi_s_final = json_number(r.at("phi_s_final"), -1);
      if (const auto t = r.find("traction"); t != r.end() && t->is_object()) {
        o.traction = true;
        // A fraction the simulator could not state counts as every sample beyond traction.
        o.traction_fraction = json_number(t->at("exceeded_fraction"), 1);
        const nlohmann::json& peak = t->at("peak_ratio");
        o.traction_peak_ratio = peak.is_number() ? peak.get<double>() : HUGE_VAL;
      }
      out.runs.push_back(o);
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("the simulator's Monte Carlo summary lacks a field: " + std::string(e.what()));
  }
}

}  // namespace

bool Rollouts::has_traction() const {
  return std::any_of(runs.begin(), runs.end(), [](const RunOutcome& o) { return o.traction; });
}

Rollouts roll_out(const RolloutSettings& settings, const std::vector<std::string>& candidate_arguments,
                  unsigned first_seed, int runs) {
  if (settings.dask) {
    std::vector<std::string> arguments = settings.arguments;
    arguments.insert(arguments.end(), candidate_arguments.begin(), candidate_arguments.end());
    Rollouts out;
    for (const std::string& text : settings.dask->run(arguments, first_seed, runs)) append_block(text, out);
    bool in_order = out.runs.size() == static_cast<std::size_t>(runs);
    for (std::size_t i = 0; in_order && i < out.runs.size(); ++i)
      in_order = out.runs[i].seed == first_seed + static_cast<unsigned>(i);
    if (!in_order)
      throw std::runtime_error(fmt::format("the Dask workers did not return seeds {} to {} in order", first_seed,
                                           first_seed + static_cast<unsigned>(runs) - 1));
    return out;
  }
  const int workers = std::max(1, std::min(settings.workers, runs));
  std::vector<RolloutBlock> blocks(static_cast<std::size_t>(workers));
  for (int w = 0, next = 0; w < workers; ++w) {
    RolloutBlock& b = blocks[static_cast<std::size_t>(w)];
    b.runs = runs / workers + (w < runs % workers ? 1 : 0);
    b.first = first_seed + static_cast<unsigned>(next);
    b.json = fmt::format("{}/block-{}.json", settings.work_directory, w);
    next += b.runs;
  }
  auto run_block = [&](RolloutBlock& b) {
    try {
      std::vector<std::string> argv = {settings.binary};
      argv.insert(argv.end(), settings.arguments.begin(), settings.arguments.end());
      argv.insert(argv.end(), candidate_arguments.begin(), candidate_arguments.end());
      argv.insert(argv.end(), {"--quiet", "--monte-carlo", std::to_string(b.runs), "--mc-first-seed",
                               std::to_string(b.first), "--json", b.json});
      SubprocessOptions options;
      options.limits = {0, 0};
      options.out = {ChildStream::discard};
      options.err = {ChildStream::capture};
      options.executable_fd = settings.executable_fd;
      b.result = run_process(argv, "", options);
    } catch (...) {
      b.error = std::current_exception();
    }
  };
  {
    std::vector<std::thread> threads;
    for (std::size_t w = 1; w < blocks.size(); ++w) threads.emplace_back(run_block, std::ref(blocks[w]));
    run_block(blocks[0]);
    for (std::thread& t : threads) t.join();
  }
  Rollouts out;
  for (RolloutBlock& b : blocks) {
    if (b.error) std::rethrow_exception(b.error);
    if (!b.result.started)
      throw std::runtime_error("cannot run the simulator " + settings.binary + ": " + b.result.error);
    if (b.result.exit_code != 0)
      throw std::runtime_error(fmt::format("the simulator failed on seeds {} to {} (exit {}): {}", b.first,
                                           b.first + static_cast<unsigned>(b.runs) - 1, b.result.exit_code,
                                           b.result.output));
    const std::optional<std::string> text = read_file(b.json);
    if (!text) throw std::runtime_error("the simulator did not write " + b.json);
    append_block(*text, out);
  }
  return out;
}

}  // namespace pcdgen
