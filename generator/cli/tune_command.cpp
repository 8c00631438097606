#include <fmt/format.h>
#include <sched.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "cli/budget_options.hpp"
#include "cli/commands.hpp"
#include "cli/number_checks.hpp"
#include "cli/output_options.hpp"
#include "cli/pipeline.hpp"
#include "io/atomic_file.hpp"
#include "io/interrupt_guard.hpp"
#include "io/subprocess.hpp"
#include "io/temporary_directory.hpp"
#include "io/text.hpp"
#include "pcdgen/settings.hpp"
#include "sim/simulator_build.hpp"
#include "tune/dask_rollouts.hpp"
#include "tune/tune.hpp"
#include "tune/tune_report.hpp"

namespace pcdgen::cli {

namespace fs = std::filesystem;

namespace {

struct TuneCommandOptions {
  std::string spec, controller = "pbvc", fragment, report, log;
  TuneSettings tune;
  int validation_runs = 0;
  std::vector<std::string> ranges;
  std::map<std::string, double> simulator_values;  // --t-final, --mc-box-s, --mc-box-r, --param-spread
  bool quiet = false;
  bool dask = false, workers_given = false;
  std::string scheduler;
};

int usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

// NAME=LO:HI, both finite numbers.
std::pair<std::string, std::pair<double, double>> parse_range(const std::string& text) {
  const std::size_t equals = text.find('='), colon = text.find(':', equals == std::string::npos ? 0 : equals);
  auto number = [&](const std::string& part, double& out) {
    char* end = nullptr;
    out = std::strtod(part.c_str(), &end);
    return !part.empty() && end == part.c_str() + part.size() && std::isfinite(out);
  };
  double lo = 0, hi = 0;
  if (equals == std::string::npos || equals == 0 || colon == std::string::npos ||
      !number(text.substr(equals + 1, colon - equals - 1), lo) || !number(text.substr(colon + 1), hi))
    throw TuneSettingsError("--range needs NAME=LO:HI with finite numbers, got '" + escape_control(text) + "'");
  return {text.substr(0, equals), {lo, hi}};
}

// OUT.md → OUT-history.png beside it.
std::string plot_path(const std::string& report) {
  fs::path p(report);
  return (p.parent_path() / (p.stem().string() + "-history.png")).string();
}

// The options that decide the result (not --workers, which does not change it, nor the outputs).
std::string reproducing_options(const TuneCommandOptions& o) {
  const TuneSettings& t = o.tune;
  std::string out =
      fmt::format("--controller {} --evaluations {} --runs {} --validation-runs {} --quantile {:g} --seed {}",
                  o.controller, t.optimiser.evaluations, t.runs, t.validation_runs, t.quantile, t.optimiser.seed);
  if (!t.search.free.empty()) out += " --free " + joined(t.search.free, ",");
  for (const std::string& r : o.ranges) out += " --range " + r;
  out += fmt::format(" --factor {:g} --max-limited-fraction {:g}", t.search.factor, t.limits.max_limited_fraction);
  if (t.limits.max_traction_fraction >= 0)
    out += fmt::format(" --max-traction-fraction {:g}", t.limits.max_traction_fraction);
  for (const auto& [flag, value] : o.simulator_values) out += fmt::format(" --{} {:g}", flag, value);
  return out;
}

int run_tune(TuneCommandOptions& o) {
  const int cores = usable_cores();
  TuneSettings& t = o.tune;
  if (!o.scheduler.empty() && o.workers_given)
    throw TuneSettingsError("--workers and --scheduler: the cluster at --scheduler has its own workers");
  if (t.rollout.workers > cores && o.scheduler.empty())
    throw TuneSettingsError(fmt::format("--workers {} is more than the {} usable cores", t.rollout.workers, cores));
  t.search.controller = o.controller;
  for (const std::string& r : o.ranges) {
    auto [name, range] = parse_range(r);
    if (!t.search.ranges.emplace(name, range).second) throw TuneSettingsError("--range names " + name + " twice");
  }
  t.validation_runs = o.validation_runs > 0 ? o.validation_runs : 2 * t.runs;
  std::vector<std::string> outputs = {o.fragment};
  if (!o.report.empty()) outputs.insert(outputs.end(), {o.report, plot_path(o.report)});
  if (!o.log.empty()) outputs.push_back(o.log);
  check_output_files(outputs, {o.spec});

  const Generated g = generate_system(o.spec);
  if (!(g.model.simulation.t_final > 0)) throw TuneSettingsError("the spec's simulation.t_final is not positive");
  const std::string main_source = simulator_main_source(g);
  const InterruptGuard guard;
  const SimulatorBuild build = build_simulator(g.model.system, g.files, main_source, o.quiet);
  const TemporaryDirectory work("tune");
  t.rollout.binary = build.binary;
  t.rollout.executable_fd = build.executable.get();
  t.rollout.work_directory = work.path();
  t.rollout.arguments = {"--controller", o.controller};
  for (const auto& [flag, value] : o.simulator_values)
    t.rollout.arguments.insert(t.rollout.arguments.end(), {"--" + flag, fmt::format("{:.17g}", value)});
  std::unique_ptr<DaskRollouts> dask;
  if (o.dask || !o.scheduler.empty()) {
    try {
      dask = std::make_unique<DaskRollouts>(DaskSettings{o.scheduler, t.rollout.workers}, build.executable.get(),
                                            work.path());
    } catch (const Interrupted&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw TuneSettingsError(e.what());  // before any candidate ran: nothing is written
    }
    t.rollout.dask = dask.get();
  }

  const bool tty = !o.quiet && ::isatty(STDERR_FILENO);
  const int total = t.optimiser.evaluations + 1;
  const TuneResult result = tune(g.model, g.plan, t, [&](const TuneResult& r) {
    if (o.quiet) return;
    const CandidateRecord& c = r.candidates.back();
    const std::string best =
        r.best >= 0 ? fmt::format("{:.4g} s", r.candidates[static_cast<std::size_t>(r.best)].objective) : "none yet";
    std::cerr << fmt::format("{}tune: candidate {}/{} ({}): p{:g} t_stop {:.4g} s{}, best {}{}", tty ? "\r" : "",
                             c.index + 1, total, c.stage, 100 * t.quantile, c.quantile_t_stop,
                             c.feasible ? "" : " (infeasible)", best, tty ? "   " : "\n");
  });
  if (tty) std::cerr << "\n";

  TuneReportContext context{o.controller,      t.quantile,       t.runs, t.validation_runs,
                            t.rollout.workers, t.optimiser.seed, "",     reproducing_options(o)};
  std::vector<std::pair<std::string, std::string>> files = {{o.fragment, tune_fragment(g.model, result, context)}};
  if (!o.report.empty()) {
    const std::string png = plot_path(o.report);
    context.plot_name = fs::path(png).filename().string();
    const std::string script = work.file("history.gp"), history = work.file("history.dat"),
                      image = work.file("history.png");
    write_file_atomically(script, tune_history_script());
    write_file_atomically(history, tune_history_data(result));
    SubprocessOptions options;
    options.limits = {120, 0};
    options.err = {ChildStream::capture};
    const SubprocessResult r = run_process(
        {"gnuplot", "-c", script, history, image,
         fmt::format("{} {}: p{:g} of t_stop per candidate", g.model.system, o.controller, 100 * t.quantile)},
        "", options);
    const std::optional<std::string> png_bytes = r.exit_code == 0 ? read_file(image) : std::nullopt;
    if (png_bytes)
      files.emplace_back(png, *png_bytes);
    else
      std::cerr << "pcdgen: warning: no history plot: gnuplot "
                << (r.started ? "failed: " + r.output : "is not installed") << "\n",
          context.plot_name.clear();
    files.emplace_back(o.report, tune_markdown(g.model, result, context));
  }
  if (!o.log.empty()) files.emplace_back(o.log, tune_log(g.model, result, context).dump(1) + "\n");
  check_interrupt();
  write_files_atomically(files);
  const CandidateRecord& best = result.candidates[static_cast<std::size_t>(result.best)];
  std::cout << fmt::format(
      "{} {}: p{:g} t_stop {:.4g} s → {:.4g} s over {} runs; on {} fresh runs {:.4g} s → {:.4g} s\nwrote {}\n",
      g.model.system, o.controller, 100 * t.quantile, result.candidates.front().quantile_t_stop, best.quantile_t_stop,
      t.runs, t.validation_runs, result.spec_validation.quantile, result.best_validation.quantile, o.fragment);
  return 0;
}

}  // namespace

std::function<int()> add_tune(CLI::App& app) {
  auto o = std::make_shared<TuneCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "Optimise the controller's gains for a quantile of t_stop, within the actuator limits and the spec's "
      "certified final error (NLopt)");
  cmd->add_option("spec", o->spec, "spec file (YAML)")->required();
  add_budget_options(cmd, &o->spec, "tuning");
  cmd->add_option("--controller", o->controller, "pbvc or pbsc")->check(CLI::IsMember({"pbvc", "pbsc"}));
  cmd->add_option("--budget", o->tune.optimiser.seconds, "wall-clock budget of the search [s] (default 600)")
      ->check(number_check(positive_number));
  cmd->add_option("--evaluations", o->tune.optimiser.evaluations, "candidates the optimiser may try (default 60)")
      ->check(CLI::Range(2, 100000));
  cmd->add_option("--runs", o->tune.runs, "closed loops per candidate (default 16)")->check(CLI::Range(1, 100000));
  cmd->add_option("--validation-runs", o->validation_runs, "fresh runs of the validation (default 2 × --runs)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--quantile", o->tune.quantile, "the quantile of t_stop minimised (default 0.9)")
      ->check(number_check({0, true, 1, false}));
  cmd->add_option("--seed", o->tune.optimiser.seed, "seed of the optimiser's global stage (default 1)")
      ->check(CLI::Range(1u, 4294967295u));
  cmd->add_option("--workers", o->tune.rollout.workers,
                  "simulator processes at once (default 1, ≤ usable cores); with --dask, the local cluster's workers")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--dask", o->dask,
                "run the rollouts on a private Dask LocalCluster (TLS, this user only) of --workers processes");
  cmd->add_option("--scheduler", o->scheduler,
                  "run the rollouts on the Dask cluster at tcp://HOST:PORT or tls://HOST:PORT (as pcdgen robustness)")
      ->check([](const std::string& v) { return v.empty() ? std::string("empty scheduler address") : std::string(); });
  cmd->add_option("--free", o->tune.search.free, "the gains to tune (default: every gain the controller uses)")
      ->delimiter(',');
  cmd->add_option("--range", o->ranges, "NAME=LO:HI: the box of one gain (default: spec ×/÷ --factor)");
  cmd->add_option("--factor", o->tune.search.factor, "default box: the spec's value ×/÷ this (default 3)")
      ->check(number_check({1, true}));
  cmd->add_option("--max-limited-fraction", o->tune.limits.max_limited_fraction,
                  "largest fraction of a run's samples at an actuator limit (default 0.02)")
      ->check(number_check({0, false, 1, false}));
  cmd->add_option("--max-traction-fraction", o->tune.limits.max_traction_fraction,
                  "largest fraction of a run's samples beyond traction (a contact needing more than μN), where the "
                  "spec has a traction block (default: the spec's setting's own worst run)")
      ->check(number_check({0, false, 1, false}));
  for (const auto& [flag, help] : std::vector<std::pair<std::string, std::string>>{
           {"t-final", "simulated time of each run [s] (default: the spec's)"},
           {"mc-box-s", "s(0) uniform in s0 ± x per coordinate (default 0.1)"},
           {"mc-box-r", "r(0) uniform in r0 ± x per coordinate (default 0.2)"},
           {"param-spread", "plant parameters scaled by 1 + U(−x, x) per run (turns realism on)"}})
    cmd->add_option_function<double>(
           "--" + flag, [o, flag = flag](double v) { o->simulator_values[flag] = v; }, help)
        ->check(simulator_option_check(flag));
  cmd->add_option("--fragment", o->fragment, "write the best setting as a YAML spec fragment to FILE")
      ->required()
      ->check(output_file());
  cmd->add_option("--report", o->report, "write the report (Markdown) to FILE, its history plot beside it")
      ->check(output_file());
  cmd->add_option("--log", o->log, "write every candidate, its constraints and runs, as JSON to FILE")
      ->check(output_file());
  cmd->add_flag("-q,--quiet", o->quiet, "no progress output");
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    if (o->tune.optimiser.seconds <= 0) o->tune.optimiser.seconds = 600;
    o->workers_given = cmd->count("--workers") > 0;
    try {
      return run_tune(*o);
    } catch (const TuneSettingsError& e) {
      std::cerr << "pcdgen tune: error: " << e.what() << "\n";
      return 1;
    } catch (const Interrupted& e) {
      return 128 + e.signal();
    }
  };
}

}  // namespace pcdgen::cli
