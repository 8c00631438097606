#include <fmt/format.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "analysis/sample_period.hpp"
#include "cli/budget_options.hpp"
#include "cli/commands.hpp"
#include "cli/mujoco_plant_source.hpp"
#include "cli/number_checks.hpp"
#include "cli/output_options.hpp"
#include "cli/pipeline.hpp"
#include "cli/simulation_text.hpp"
#include "emit/template_renderer.hpp"
#include "io/atomic_file.hpp"
#include "io/interrupt_guard.hpp"
#include "io/subprocess.hpp"
#include "io/temporary_directory.hpp"
#include "io/text.hpp"
#include "pcdgen/settings.hpp"
#include "sim/clearance.hpp"
#include "sim/csv_schema.hpp"
#include "sim/plot.hpp"
#include "sim/run_viewer.hpp"
#include "sim/simulator_build.hpp"
#include "spec/spec_reader.hpp"

namespace pcdgen::cli {

namespace fs = std::filesystem;

namespace {
struct SimulateOptions {
  std::string spec, controller = "pbvc", out = "out", html;  // html: the run viewer's page ("-": stdout)
  double t_final = 0, dt = 0, rate = 0;
  double separation = -1;
  std::map<std::string, double> switching_values;  // --delta-m, --eps-v, --eps-r, --eps-dr
  bool no_settle = false, no_plot = false, quiet = false, realism = false, no_realism = false;
  std::map<std::string, double> realism_values;
  int seed = 0, monte_carlo = 0;
  std::map<std::string, double> monte_carlo_values;  // --mc-box-s, --mc-box-r, --mc-position-tol, --mc-heading-tol
  std::map<std::string, double>
      robustness_values;           // --inertia-error, --adaptation-gain, --sliding-gain, --sliding-layer
  std::string plant = "ideal";     // or mujoco: the spec's plant block (docs/physics.md)
  double friction = 0;             // > 0: the MuJoCo plant's sliding friction instead of the spec's
  double traction_limit = 0;       // > 0: the controller's traction-limited command, with this margin
  bool no_traction_limit = false;  // off, also where the spec's traction.command_margin sets it
  std::string traction_text;       // --traction-limit[=MARGIN] as given (CLI11's flag value is text)
  std::vector<std::string> plant_arguments, libraries;  // the MuJoCo simulator's --mjcf ...; -lmujoco
};

std::vector<std::string> names(const std::vector<NamedSymbol>& v) {
  std::vector<std::string> out;
  for (const auto& s : v) out.push_back(s.name);
  return out;
}

// The CSV's coordinates and inputs with the units the model knows (the spec's `units` block).
CsvColumnUnits csv_units(const Model& model) {
  CsvColumnUnits u{names(model.s), model.q_units, names(model.inputs), model.input_units, model.s.size()};
  for (const auto& r : model.r) u.coordinates.push_back(r.name);
  return u;
}

std::vector<std::string> parameter_names(const Model& model) {
  std::vector<std::string> out;
  for (const auto& p : model.parameters) out.push_back(p.name.name);
  return out;
}

std::string read_output(const std::string& path) {
  std::optional<std::string> text = read_file(path);
  if (!text) throw std::runtime_error("the simulator did not write " + path);
  return std::move(*text);
}

nlohmann::json parse_summary(const std::string& text, const std::string& what) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("the simulator wrote an unreadable " + what + ": " + e.what());
  }
}

void make_output_directory(const std::string& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw OutputError(out + ": error: cannot make the output directory: " +
                      (ec ? ec.message() : std::string("it exists and is not a directory")));
}

// The simulator's options, in its own syntax (templates/simulate_main.cpp.mustache).
std::vector<std::string> simulator_arguments(const SimulateOptions& o) {
  std::vector<std::string> a = {"--controller", o.controller};
  auto number = [&](const std::string& flag, double v) { a.insert(a.end(), {flag, fmt::format("{:.17g}", v)}); };
  if (o.realism) a.push_back("--realism");
  if (o.no_realism) a.push_back("--no-realism");
  for (const auto& [flag, value] : o.realism_values) number("--" + flag, value);
  if (o.seed > 0) a.insert(a.end(), {"--seed", std::to_string(o.seed)});
  if (o.t_final > 0) number("--t-final", o.t_final);
  if (o.quiet) a.push_back("--quiet");
  for (const auto& [flag, value] : o.robustness_values) number("--" + flag, value);
  if (o.dt > 0) number("--dt", o.dt);
  if (o.rate > 0) number("--rate", o.rate);
  for (const auto& [flag, value] : o.switching_values) number("--" + flag, value);
  if (o.no_settle) a.push_back("--no-settle");
  if (o.separation >= 0) number("--separation", o.separation);
  if (o.traction_limit > 0) a.push_back(fmt::format("--traction-limit={:.17g}", o.traction_limit));
  if (o.no_traction_limit) a.push_back("--no-traction-limit");
  // A Monte Carlo study runs every run with the options above.
  if (o.monte_carlo > 0) {
    a.insert(a.end(), {"--monte-carlo", std::to_string(o.monte_carlo)});
    for (const auto& [flag, value] : o.monte_carlo_values) number("--" + flag, value);
  }
  return a;
}

// The options' run length with the spec's defaults, refused here (exit 1, at the spec's simulation
// block) rather than by the simulator after it is compiled.
void check_run_length(const SimulateOptions& o, const SimulationSetup& spec) {
  const double t_final = o.t_final > 0 ? o.t_final : spec.t_final, dt = o.dt > 0 ? o.dt : spec.dt;
  const double rate = o.rate > 0 ? o.rate : spec.control_rate;
  if (const std::string problem = run_length_problem(t_final, dt, rate > 0 ? 1 / rate : 0); !problem.empty()) {
    const SourceLocation where = spec.where.file.empty() ? SourceLocation{o.spec, 0, 0} : spec.where;
    throw SpecError(where,
                    fmt::format("simulation with t_final = {:g} s, dt = {:g} s, control rate = {}: {}", t_final, dt,
                                rate > 0 ? fmt::format("{:g} Hz", rate) : std::string("every step"), problem));
  }
}

// The control period against the damping gains (analysis/sample_period.hpp): a warning, the run
// goes ahead as asked.
void warn_about_the_period(const SimulateOptions& o, const Generated& g) {
  const SimulationSetup& spec = g.model.simulation;
  const double rate = o.rate > 0 ? o.rate : spec.control_rate, dt = o.dt > 0 ? o.dt : spec.dt;
  const double period = rate > 0 ? 1 / rate : dt;
  if (!(period > 0)) return;
  for (const SamplePeriodWarning& w : sample_period_warnings(g.model, g.decomposition, g.plan.terms(), period))
    std::cerr << fmt::format("pcdgen: warning: at T = {:g} s, {}\n", period, w.text());
}

// Runs the checked simulator binary (by its open descriptor) without a shell; its progress and
// messages go to pcdgen's standard error. Returns its exit code.
int run_simulator(const SimulatorBuild& build, const std::vector<std::string>& arguments) {
  std::vector<std::string> argv = {build.binary};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  SubprocessOptions options;
  options.limits = {0, 0};  // as long as the run asks for; Ctrl-C stops it
  // Standard output carries pcdgen's results alone (with `--html -`, the page): anything the
  // simulator prints goes to standard error.
  options.out = {ChildStream::file, STDERR_FILENO};
  options.err = {ChildStream::inherit};
  options.executable_fd = build.executable.get();
  const SubprocessResult r = run_process(argv, "", options);
  if (!r.started) throw std::runtime_error("cannot run the simulator " + build.binary + ": " + r.error);
  if (r.exit_code < 0) throw std::runtime_error("the simulator " + build.binary + " " + r.error);
  return r.exit_code;
}

// The simulator's exit 1 with the temporary directory's file system full is the machine's state
// (TMPDIR on a small tmpfs), an output error (exit 1) rather than an internal one. The simulator's
// own message, with the system's reason, is above.
void refuse_unwritten_results(int code, const TemporaryDirectory& work) {
  struct statvfs fs_state {};
  if (code == 1 && ::statvfs(work.path().c_str(), &fs_state) == 0 &&
      static_cast<double>(fs_state.f_bavail) * static_cast<double>(fs_state.f_frsize) < 1 << 20)
    throw OutputError(work.path() +
                      ": error: no space left on device for the simulator's results (set TMPDIR to a "
                      "directory with room)");
}

// Compiles (or takes from the cache) and runs the simulator. It writes into a private temporary
// directory; the results are then installed all together (write_files_atomically), so a failed
// or interrupted run changes nothing in --out, and no user path reaches the simulator, gnuplot
// or a shell.
int run_simulation(const SimulateOptions& o, const Generated& g, const std::string& main_source) {
  // Refused before anything is compiled or run; the directory itself is made only at the end.
  if (std::error_code ec; fs::exists(o.out, ec) && !fs::is_directory(o.out, ec))
    throw OutputError(o.out + ": error: the output directory exists and is not a directory");
  const InterruptGuard guard;  // declared first: it re-raises a signal after the cleanup below
  const SimulatorBuild build = build_simulator(g.model.system, g.files, main_source, o.quiet, o.libraries);
  if (!o.quiet)
    std::cerr << (build.cached ? "pcdgen: simulator from cache: "
                  : build.kept ? "pcdgen: compiled simulator: "
                               : "pcdgen: compiled simulator (not kept): ")
              << build.binary << "\n";
  const TemporaryDirectory work("simulate");
  const std::string stem =
      (fs::path(o.out) / (g.model.system + "-" + o.controller + (o.plant == "ideal" ? "" : "-" + o.plant))).string();
  std::vector<std::string> arguments = simulator_arguments(o);
  arguments.insert(arguments.end(), o.plant_arguments.begin(), o.plant_arguments.end());

  if (o.monte_carlo > 0) {
    const std::string mc = stem + "-montecarlo.json", produced = work.file("montecarlo.json");
    arguments.insert(arguments.end(), {"--json", produced});
    if (const int code = run_simulator(build, arguments); code != 0) {
      refuse_unwritten_results(code, work);
      throw std::runtime_error(fmt::format("the Monte Carlo run failed (exit {})", code));
    }
    const std::string text = read_output(produced);
    const nlohmann::json r = parse_summary(text, "Monte Carlo summary");
    check_interrupt();
    make_output_directory(o.out);
    write_files_atomically({{mc, text}});
    const nlohmann::json& rule = r["success_rule"];
    const std::string position = rule["position_tolerance"].is_number()
                                     ? fmt::format(", position ≤ {:.4g}", rule["position_tolerance"].get<double>())
                                     : std::string();
    std::cout << fmt::format(
        "{} {} Monte Carlo over {} runs: stopped {:.0f}%, success {:.0f}% (ϕs ≤ {:.4g}, shape ≤ {:.4g} rad{}); "
        "position error median {:.4g}, p90 {:.4g}, worst {:.4g}\nwrote {}\n",
        g.model.system, o.controller, r["count"].get<int>(), 100 * r["stop_rate"].get<double>(),
        100 * r["success_rate"].get<double>(), rule["phi_s_final_at_most"].get<double>(),
        rule["heading_tolerance_rad"].get<double>(), position, r["error_s_final"]["median"].get<double>(),
        r["error_s_final"]["p90"].get<double>(), r["error_s_final"]["worst"].get<double>(), mc);
    std::cout << monte_carlo_clearance_text(r) << spread_text(r, parameter_names(g.model));
    return 0;
  }

  const std::string csv = stem + ".csv", json = stem + ".json", png = stem + ".png", schema = stem + ".schema.json";
  const std::string produced_csv = work.file("run.csv"), produced_json = work.file("run.json");
  arguments.insert(arguments.end(), {"--csv", produced_csv, "--json", produced_json});
  const int status = run_simulator(build, arguments);
  if (status == 5) return 1;  // the MuJoCo plant refused the spec's plant block; its message is above
  if (status != 0 && status != 4) {
    refuse_unwritten_results(status, work);
    throw std::runtime_error(fmt::format("the simulator failed (exit {})", status));
  }
  std::vector<std::pair<std::string, std::string>> outputs = {{csv, read_output(produced_csv)},
                                                              {json, read_output(produced_json)}};
  nlohmann::json summary = parse_summary(outputs[1].second, "summary");
  if (g.model.control.obstacles) {  // sim/clearance.hpp: the clearance columns and their least values
    outputs[0].second = add_clearance_columns(*g.model.control.obstacles, g.model.ns(), outputs[0].second, summary);
    outputs[1].second = summary.dump(2) + "\n";
  }
  const std::string& csv_text = outputs[0].second;
  outputs.emplace_back(schema, csv_table_schema(csv_units(g.model), csv_text.substr(0, csv_text.find('\n'))));
  bool plotted = false;
  if (!o.no_plot) {
    PlotRequest plot{produced_csv,
                     work.file("plot.png"),
                     fmt::format("{} — {}", g.model.system, controller_title(o.controller)),
                     names(g.model.s),
                     names(g.model.r),
                     summary["t_stop"].is_null() ? -1.0 : summary["t_stop"].get<double>(),
                     names(g.model.inputs)};
    plot.progress = !o.quiet;
    std::string error;
    plotted = run_gnuplot(plot, work.path(), error);
    if (plotted)
      outputs.emplace_back(png, read_output(plot.png));
    else
      std::cerr << "pcdgen: warning: no plot: " << error
                << (fs::exists(png) ? "; the existing " + png + " is from an earlier run" : std::string()) << "\n";
  }
  std::string page;
  if (!o.html.empty()) {
    const RunViewerRequest viewer{g.model.system,
                                  g.model.description,
                                  controller_title(o.controller),
                                  names(g.model.s),
                                  names(g.model.r),
                                  names(g.model.inputs),
                                  summary["t_stop"].is_null() ? -1.0 : summary["t_stop"].get<double>()};
    page = run_viewer_html(viewer, outputs[0].second);
    if (!writes_to_stdout({o.html})) outputs.emplace_back(o.html, page);
  }
  check_interrupt();
  make_output_directory(o.out);
  write_files_atomically(outputs);
  // With the page on standard output, it alone goes there; the run's lines go to standard error.
  std::ostream& said = writes_to_stdout({o.html}) ? std::cerr : std::cout;
  if (!page.empty() && writes_to_stdout({o.html})) print_to_stdout(page);
  said << fmt::format(
      "{} {}: converged = {}, t_stop = {}, phi_s = {:.4g}, error = {:.4g}\n", g.model.system, o.controller,
      summary["converged"].get<bool>() ? "yes" : "no",
      summary["t_stop"].is_null() ? std::string("-") : fmt::format("{:.3f} s", summary["t_stop"].get<double>()),
      summary["phi_s_final"].get<double>(), summary["error_final"].get<double>());
  if (summary["pbsc_final"].is_object()) said << pbsc_unfinished_text(summary) << "\n";
  if (summary.contains("slip"))
    said << fmt::format(
        "MuJoCo plant: slip peak {:.4g} m/s, above {:g} m/s at {:.2f} % of samples; friction "
        "at the cone at {:.2f} %; max ‖As ṡ‖ = {:.4g}\n",
        summary["slip"]["peak"].get<double>(), summary["slip"]["threshold"].get<double>(),
        100 * summary["slip"]["fraction"].get<double>(),
        100 * summary["friction_cone"]["fraction_at_cone"].get<double>(),
        summary["max_constraint_residual"].get<double>());
  if (summary.contains("traction_limit") && summary["traction_limit"].is_object()) {
    const nlohmann::json& t = summary["traction_limit"];
    said << fmt::format(
        "traction limit (margin {:g}): command scaled at {:.2f} % of samples, least scale {:.4g}, mean {:.4g}; "
        "{} samples beyond traction at every scale\n",
        t["margin"].get<double>(), 100 * t["scaled_fraction"].get<double>(), t["least_scale"].get<double>(),
        t["mean_scale"].get<double>(), t["infeasible_samples"].get<long>());
  }
  said << spread_text(summary, parameter_names(g.model));
  if (summary.contains("clearance") && summary["clearance"]["least"].is_number())
    said << fmt::format("clearance: least {:.4g} m ({}, t = {:.3f} s) over {} samples\n",
                        summary["clearance"]["least"].get<double>(),
                        summary["clearance"]["least_to"].get<std::string>(),
                        summary["clearance"][summary["clearance"]["least_to"].get<std::string>()]["t"].get<double>(),
                        summary["clearance"]["samples"].get<std::size_t>());
  if (summary.contains("clearance") && summary["clearance"]["contact"].is_object()) {
    const nlohmann::json& c = summary["clearance"]["contact"];
    said << fmt::format(
        "first contact at t = {:.3f} s; an input was at its limit on {} of the {} samples of the approach\n",
        c["t"].get<double>(), c["clipped_samples"].get<long>(), c["approach_samples"].get<long>());
  }
  if (g.model.control.obstacles && summary["switches"].is_array() && !summary["switches"].empty())
    said << fmt::format(
        "PBSC obstacle rule: {} switch(es) logged, {} manifold(s) refused, {} fallback switch(es) with none clear\n",
        summary["switches"].size(), summary["switch_refused_candidates"].get<long>(),
        summary["switch_fallbacks"].get<long>());
  said << "wrote " << csv << ", " << schema << ", " << json << (plotted ? ", " + png : "")
       << (!o.html.empty() && !writes_to_stdout({o.html}) ? ", " + o.html : "") << "\n";
  if (summary["status"] != "ok") {
    std::cerr << "pcdgen: simulation stopped: " << summary["status"].get<std::string>() << "\n";
    return 4;
  }
  return 0;
}
}  // namespace

// The MuJoCo simulator's main (templates/simulate_mujoco_main.cpp.mustache) from the spec's plant
// block, whose names are MJCF identifiers (spec/plant_block.cpp), safe in a C++ string literal.
// The MJCF's resolved path goes to the simulator as an argument, never into the source.
std::string mujoco_main_source(SimulateOptions& o, kainjow::mustache::data& data) {
  if (o.monte_carlo > 0)
    throw SpecError({o.spec, 0, 0}, "--monte-carlo runs on the built-in plant only (--plant ideal)");
  if (o.realism || !o.realism_values.empty())
    throw SpecError({o.spec, 0, 0}, "realism is the built-in plant's; the MuJoCo plant has its own physics");
  const Spec spec = read_spec_file(o.spec);
  if (!spec.plant)
    throw SpecError({o.spec, 0, 0}, "--plant mujoco needs the spec's 'plant' block (mjcf:, joints:, actuators:)");
  const PlantBlock& p = *spec.plant;
  const auto number = [](double v) { return fmt::format("{:.17g}", v); };
  set_mujoco_plant_data(p, data);
  o.plant_arguments = {"--mjcf", resolve_plant_mjcf(p, o.spec), "--spec-file", o.spec};
  if (o.friction > 0) o.plant_arguments.insert(o.plant_arguments.end(), {"--friction", number(o.friction)});
  o.libraries = {"-lmujoco"};
  std::set<std::string> keys = mujoco_plant_keys();
  keys.insert({"version", "system", "spec_hash"});
  return render_template("simulate_mujoco_main.cpp.mustache", data, keys);
}

std::function<int()> add_simulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Generate, compile and run a closed-loop PBVC, PBSC, adaptive PBVC, robust PBSC or cancellation-baseline "
      "simulation");
  cmd->add_option("spec", o->spec, "spec file (YAML)")->required();
  add_budget_options(cmd, &o->spec, "simulation");
  cmd->add_option("--controller", o->controller,
                  "pbvc (time-varying, Th. 2), pbsc (switching, Th. 3), adaptive-pbvc and robust-pbsc (Sec. IV-D, "
                  "for parameters marked uncertain) or cancellation (the feedback-linearising baseline of eq. 32, "
                  "under PBVC's reference)")
      ->check(CLI::IsMember({"pbvc", "pbsc", "cancellation", "adaptive-pbvc", "robust-pbsc"}));
  cmd->add_option("--t-final", o->t_final, "simulated time [s] (default: the spec's simulation.t_final)")
      ->check(simulator_option_check("t-final"));
  cmd->add_option("--dt", o->dt, "integration step [s] (default: the spec's simulation.dt)")
      ->check(simulator_option_check("dt"));
  cmd->add_option("--rate", o->rate, "control rate [Hz], zero-order hold (default: the spec's, else every step)")
      ->check(simulator_option_check("rate"));
  for (const auto& field : switching_fields) {
    if (field.flag.empty()) continue;
    const std::string flag(field.flag);
    cmd->add_option_function<double>(
           "--" + flag, [o, flag](double v) { o->switching_values[flag] = v; }, std::string(field.help))
        ->check(simulator_option_check(flag));
  }
  cmd->add_flag("--no-settle", o->no_settle, "PBSC: no practice check (Theorem 3's conditions only)");
  cmd->add_option("--separation", o->separation, "PBSC: separation D of condition (28)")
      ->check(simulator_option_check("separation"));
  cmd->add_flag("--realism", o->realism, "emulate a real robot (Sec. V-D) with the spec's simulation.realism values");
  cmd->add_flag("--no-realism", o->no_realism, "ideal plant and sensing even if the spec has simulation.realism");
  for (const auto& field : realism_fields) {
    const std::string flag(field.flag);
    cmd->add_option_function<double>(
           "--" + flag, [o, flag](double v) { o->realism_values[flag] = v; }, std::string(field.help))
        ->check(simulator_option_check(flag));
  }
  cmd->add_option("--seed", o->seed, "seed of the noise and parameter draws (realism)")->check(CLI::PositiveNumber);
  CLI::Option* monte_carlo = cmd->add_option("--monte-carlo", o->monte_carlo,
                                             "run N seeds with realism; writes <system>-<controller>-montecarlo.json")
                                 ->check(CLI::Range(1, 10000));
  for (const auto& [flag, help] : std::vector<std::pair<std::string, std::string>>{
           {"mc-box-s", "Monte Carlo: s(0) uniform in s0 ± x per coordinate (default 0.1)"},
           {"mc-box-r", "Monte Carlo: r(0) uniform in r0 ± x per coordinate (default 0.2)"},
           {"mc-position-tol",
            "Monte Carlo success: also final position error ≤ x (units of s; default: not required)"},
           {"mc-heading-tol", "Monte Carlo success: every final shape error ≤ x rad (default 0.0873, 5°)"},
           {"inertia-error", "the plant's uncertain parameters nominal·(1 ± x), x in [0, 1), signs from --seed"},
           {"adaptation-gain", "adaptive PBVC: γ, with Γ = γ diag((upper − lower)²) (default 1)"},
           {"sliding-gain", "robust PBSC: a constant η (default: the bound on σ̄(Q̃sr) at each state)"},
           {"sliding-layer", "robust PBSC: φ of sat(νs/φ) once r has settled (default 0.05)"}}) {
    const bool monte_carlo = flag.rfind("mc-", 0) == 0;
    cmd->add_option_function<double>(
           "--" + flag,
           [o, flag = flag, monte_carlo](double v) {
             (monte_carlo ? o->monte_carlo_values : o->robustness_values)[flag] = v;
           },
           help)
        ->check(simulator_option_check(flag));
  }
  cmd->add_option("--out", o->out, "output directory (default: out)")->check(output_directory());
  cmd->add_option("--plant", o->plant,
                  "ideal (pcdgen's own plant, the constraint exact) or mujoco (the spec's plant block: MuJoCo's "
                  "contacts and friction, docs/physics.md)")
      ->check(CLI::IsMember({"ideal", "mujoco"}));
  cmd->add_option("--friction", o->friction, "MuJoCo plant: the sliding friction of every geom that has friction")
      ->check(CLI::Validator(
          [](std::string& text) {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            // NaN fails both comparisons: refused like every value outside (0, 10].
            return end != text.c_str() && *end == '\0' && v > 0 && v <= 10
                       ? std::string()
                       : "a sliding friction coefficient in (0, 10], not '" + text + "'";
          },
          "MU"));
  cmd->add_flag("--traction-limit{0.95}", o->traction_text,
                "scale each command so that every contact of the spec's traction block needs at most MARGIN·μN "
                "(--traction-limit=MARGIN, MARGIN in (0, 1]; alone: 0.95), on either plant")
      ->check(simulator_option_check("traction-limit"));
  cmd->add_flag("--no-traction-limit", o->no_traction_limit,
                "the command as computed, also where the spec's traction.command_margin limits it by default")
      ->excludes("--traction-limit");
  cmd->add_flag("--no-plot", o->no_plot, "skip the PNG plot");
  cmd->add_option("--html", o->html,
                  "also write the run viewer: one self-contained HTML page (animation, ϕs, inputs, time slider); "
                  "'-' for standard output")
      ->check(output_file())
      ->excludes(monte_carlo);  // a study has no single run to show
  cmd->add_flag("-q,--quiet", o->quiet, "no progress output");
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    if (!o->traction_text.empty()) o->traction_limit = std::strtod(o->traction_text.c_str(), nullptr);  // checked
    if (o->friction > 0 && o->plant != "mujoco") throw SpecError({o->spec, 0, 0}, "--friction needs --plant mujoco");
    // The plant block is checked before the (possibly long) analysis.
    if (o->plant == "mujoco") {
      const Spec spec = read_spec_file(o->spec);
      if (!spec.plant)
        throw SpecError({o->spec, 0, 0}, "--plant mujoco needs the spec's 'plant' block (mjcf:, joints:, actuators:)");
      resolve_plant_mjcf(*spec.plant, o->spec);
      // The spec's realism would turn the MuJoCo simulator down after the compile, as an
      // internal failure: say so here, at the block, with the way out.
      if (spec.simulation.realism.value.enabled && !o->no_realism)
        throw SpecError(spec.simulation.realism.where,
                        "'simulation.realism' is the built-in plant's (sensor noise, parameter spread); the MuJoCo "
                        "plant has its own physics: add --no-realism to run it");
    }
    const Generated g = generate_system(o->spec);
    check_run_length(*o, g.model.simulation);
    if (o->traction_limit > 0 && g.model.traction.contacts.empty())
      throw SpecError({o->spec, 0, 0},
                      "--traction-limit needs the spec's traction block (traction:); " + g.model.system + " has none");
    if (!o->html.empty() && !writes_to_stdout({o->html})) check_output_files({o->html}, {o->spec});
    if (!o->quiet) warn_about_the_period(*o, g);
    kainjow::mustache::data stamp = simulator_main_stamp(g);
    const std::string main_source = o->plant == "mujoco" ? mujoco_main_source(*o, stamp) : simulator_main_source(g);
    try {
      return run_simulation(*o, g, main_source);
    } catch (const Interrupted& e) {
      return 128 + e.signal();  // only if the re-raised signal did not end pcdgen (a caller's handler)
    }
  };
}

}  // namespace pcdgen::cli
