#include <fmt/format.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "analysis/front_half.hpp"
#include "cli/budget_options.hpp"
#include "cli/commands.hpp"
#include "cli/number_checks.hpp"
#include "cli/output_options.hpp"
#include "cli/pipeline.hpp"
#include "design/design.hpp"
#include "io/atomic_file.hpp"
#include "io/interrupt_guard.hpp"
#include "io/subprocess.hpp"
#include "io/temporary_directory.hpp"
#include "io/text.hpp"
#include "pcdgen/settings.hpp"
#include "sim/simulator_build.hpp"
#include "tune/dask_rollouts.hpp"
#include "tune/switching_sets.hpp"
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
  int switching_candidates = 0;  // > 0: search over design's first N D-optimal switching sets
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

// pbvc, pbsc, or both comma-separated (a joint search), each once.
std::vector<std::string> controllers_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string name = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (name != "pbvc" && name != "pbsc")
      throw TuneSettingsError("--controller: expected pbvc, pbsc or pbvc,pbsc, got '" + escape_control(text) + "'");
    if (std::find(out.begin(), out.end(), name) != out.end())
      throw TuneSettingsError("--controller names " + name + " twice");
    out.push_back(name);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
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
  if (o.switching_candidates > 0) out += fmt::format(" --switching-candidates {}", o.switching_candidates);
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
  t.search.controllers = controllers_of(o.controller);
  for (const std::string& r : o.ranges) {
    auto [name, range] = parse_range(r);
    if (!t.search.ranges.emplace(name, range).second) throw TuneSettingsError("--range names " + name + " twice");
  }
  t.validation_runs = o.validation_runs > 0 ? o.validation_runs : 2 * t.runs;
  std::vector<std::string> outputs = {o.fragment};
  if (!o.report.empty()) outputs.insert(outputs.end(), {o.report, plot_path(o.report)});
  if (!o.log.empty()) outputs.push_back(o.log);
  check_output_files(outputs, {o.spec});

  const InterruptGuard guard;
  const TemporaryDirectory work("tune");
  const bool tty = !o.quiet && ::isatty(STDERR_FILENO);
  const int total = t.optimiser.evaluations + 1;
  // One search over the gains of one generated spec: its simulator compiled (cached), its runs
  // here or on Dask.
  auto search = [&](const Generated& g, const std::string& label) {
    if (!(g.model.simulation.t_final > 0)) throw TuneSettingsError("the spec's simulation.t_final is not positive");
    const SimulatorBuild build = build_simulator(g.model.system, g.files, simulator_main_source(g), o.quiet);
    TuneSettings s = t;
    s.rollout.binary = build.binary;
    s.rollout.executable_fd = build.executable.get();
    s.rollout.work_directory = work.path();
    s.rollout.arguments = {};
    for (const auto& [flag, value] : o.simulator_values)
      s.rollout.arguments.insert(s.rollout.arguments.end(), {"--" + flag, fmt::format("{:.17g}", value)});
    std::unique_ptr<DaskRollouts> dask;
    if (o.dask || !o.scheduler.empty()) {
      try {
        dask = std::make_unique<DaskRollouts>(DaskSettings{o.scheduler, s.rollout.workers}, build.executable.get(),
                                              work.path());
      } catch (const Interrupted&) {
        throw;
      } catch (const std::runtime_error& e) {
        throw TuneSettingsError(e.what());  // before any candidate ran: nothing is written
      }
      s.rollout.dask = dask.get();
    }
    TuneResult r = tune(g.model, g.plan, s, [&](const TuneResult& r) {
      if (o.quiet) return;
      const CandidateRecord& c = r.candidates.back();
      const std::string best =
          r.best >= 0
              ? fmt::format("{:.4g}{}", r.candidates[static_cast<std::size_t>(r.best)].objective, r.joint() ? "" : " s")
              : "none yet";
      std::string quantiles;
      for (const ControllerOutcome& k : c.controllers)
        quantiles += fmt::format("{}{:.4g} s", quantiles.empty() ? "" : " / ", k.quantile_t_stop);
      std::cerr << fmt::format("{}tune: {}candidate {}/{} ({}): p{:g} t_stop {}{}, best {}{}", tty ? "\r" : "", label,
                               c.index + 1, total, c.stage, 100 * t.quantile, quantiles,
                               c.feasible ? "" : " (infeasible)", best, tty ? "   " : "\n");
    });
    if (tty) std::cerr << "\n";
    return r;
  };

  std::vector<SwitchingSetRun> sets;
  int chosen = -1;
  std::optional<Generated> chosen_spec;
  TuneResult result;
  if (o.switching_candidates == 0) {
    chosen_spec = generate_system(o.spec);
    result = search(*chosen_spec, "");
  } else {
    if (std::find(t.search.controllers.begin(), t.search.controllers.end(), "pbsc") == t.search.controllers.end())
      throw TuneSettingsError(
          "--switching-candidates: the switching set is PBSC's; give --controller pbsc (or pbvc,pbsc)");
    // "The spec's own level" of traction would be each set's own baseline, with a set the spec
    // does not have: not a limit the spec's setting met. Without a stated limit, none may slip.
    if (t.limits.max_traction_fraction < 0) t.limits.max_traction_fraction = 0;
    const FrontHalf front = front_half(o.spec);
    const SwitchingDesign design = design_switching_set(front.model, front.decomposition, DesignOptions{});
    if (!design.evaluated) throw TuneSettingsError("--switching-candidates: no D-optimal design: " + design.reason);
    if (static_cast<int>(design.candidates.size()) < o.switching_candidates)
      throw TuneSettingsError(fmt::format(
          "--switching-candidates {}: pcdgen design finds {} distinct D-optimal set(s) of {} from its starts",
          o.switching_candidates, design.candidates.size(), front.model.system));
    for (int i = 0; i < o.switching_candidates; ++i) {
      SwitchingSetRun run;
      run.index = i + 1;
      run.points = design.candidates[static_cast<std::size_t>(i)];
      run.log_det = design.candidate_log_dets[static_cast<std::size_t>(i)];
      // The set's own generation: its own D, c̄, λ̄ and εv* (never another set's).
      Generated g =
          generate_system_of_text(spec_with_switching_set(front.spec.source, front.model, run.points), o.spec);
      if (!g.plan.thresholds().available) {
        run.refused = true;
        run.reason = g.plan.thresholds().reason;
        sets.push_back(std::move(run));
        continue;
      }
      run.D = g.plan.thresholds().value.manifold_separation;
      run.eps_v_bound = g.plan.thresholds().value.eps_v_bound;
      try {
        run.result = search(g, fmt::format("set {}/{}: ", run.index, o.switching_candidates));
        run.tuned = true;
      } catch (const TuneSettingsError& e) {
        run.reason = e.what();
      }
      // Every set's joint objective in the units of the first tuned one, so the sets compare.
      if (run.tuned && t.objective_units.empty() && run.result.joint())
        for (const ControllerComparison& k : run.result.comparisons) t.objective_units.push_back(k.spec_quantile);
      if (run.tuned && (chosen < 0 || set_objective(run) < set_objective(sets[static_cast<std::size_t>(chosen - 1)])))
        chosen = run.index, chosen_spec = std::move(g);
      sets.push_back(std::move(run));
    }
    if (chosen < 0) {
      std::string why;
      for (const SwitchingSetRun& s : sets)
        why += fmt::format("{}set {}: {}", why.empty() ? "" : "; ", s.index,
                           s.refused ? "refused: " + s.reason : s.reason);
      throw TuneSettingsError("no switching set gives a setting: " + why);
    }
    result = sets[static_cast<std::size_t>(chosen - 1)].result;
  }
  const Generated& g = *chosen_spec;

  TuneReportContext context;
  context.controller = o.controller, context.quantile = t.quantile, context.runs = t.runs;
  context.validation_runs = t.validation_runs, context.workers = t.rollout.workers, context.seed = t.optimiser.seed;
  context.command = reproducing_options(o);
  if (chosen > 0) {
    context.preamble = switching_sets_markdown(g.model, sets, chosen);
    context.extra = switching_sets_json(g.model, sets, chosen);
    const SwitchingSetRun& set = sets[static_cast<std::size_t>(chosen - 1)];
    context.pbsc_fragment = fmt::format(
                                "    # The switching set: pcdgen design's D-optimal candidate {} of {}, certified on "
                                "its own (D = {:.6g}).\n",
                                set.index, sets.size(), set.D) +
                            switching_set_fragment(g.model, set.points);
  }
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
  for (std::size_t i = 0; i < result.comparisons.size(); ++i) {
    const ControllerComparison& k = result.comparisons[i];
    std::cout << fmt::format(
        "{} {}: p{:g} t_stop {:.4g} s → {:.4g} s over {} runs; on {} fresh runs {:.4g} s → {:.4g} s\n", g.model.system,
        k.controller, 100 * t.quantile, result.candidates.front().controllers[i].quantile_t_stop,
        best.controllers[i].quantile_t_stop, t.runs, t.validation_runs, k.spec_validation.quantile,
        k.best_validation.quantile);
  }
  std::cout << "wrote " << o.fragment << "\n";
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
  cmd->add_option("--controller", o->controller,
                  "pbvc, pbsc, or pbvc,pbsc: both at once over their shared gains (a joint search)");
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
  cmd->add_option(
         "--switching-candidates", o->switching_candidates,
         "PBSC: search over the first N of pcdgen design's D-optimal switching sets, each certified on its own")
      ->check(CLI::Range(1, 64));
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
           {"t-final",
            "simulated time of each run [s] (default: the spec's); the constraints' sample fractions are of "
            "these samples, so a longer run dilutes them"},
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
