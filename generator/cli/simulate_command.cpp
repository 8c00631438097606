#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli/budget_options.hpp"
#include "cli/commands.hpp"
#include "cli/pipeline.hpp"
#include "emit/template_renderer.hpp"
#include "sim/plot.hpp"
#include "sim/simulator_build.hpp"

namespace pcdgen::cli {

namespace fs = std::filesystem;

namespace {
struct SimulateOptions {
  std::string spec, controller = "pbvc", out = "out";
  double t_final = 0, dt = 0, rate = 0;
  double delta_m = -1, eps_v = -1, eps_r = -1, separation = -1;
  bool no_plot = false, quiet = false, realism = false, no_realism = false;
  std::map<std::string, double> realism_values;
  int seed = 0, monte_carlo = 0;
  std::map<std::string, double> monte_carlo_values;  // --mc-box-s, --mc-box-r, --mc-position-tol, --mc-heading-tol
};

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::vector<std::string> names(const std::vector<NamedSymbol>& v) {
  std::vector<std::string> out;
  for (const auto& s : v) out.push_back(s.name);
  return out;
}
}  // namespace

std::function<int()> add_simulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Generate, compile and run a closed-loop PBVC or PBSC simulation");
  cmd->add_option("spec", o->spec, "spec file (YAML)")->required();
  add_budget_options(cmd, &o->spec, "simulation");
  cmd->add_option("--controller", o->controller, "pbvc (time-varying, Th. 2) or pbsc (switching, Th. 3)")
      ->check(CLI::IsMember({"pbvc", "pbsc"}));
  cmd->add_option("--t-final", o->t_final, "simulated time [s] (default: the spec's simulation.t_final)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--dt", o->dt, "integration step [s] (default: the spec's simulation.dt)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--rate", o->rate, "control rate [Hz], zero-order hold (default: the spec's, else every step)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--delta-m", o->delta_m, "PBSC: strip half-width δm around the switching manifold")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--eps-v", o->eps_v, "PBSC: switch only when ‖νs‖ ≤ εv")->check(CLI::NonNegativeNumber);
  cmd->add_option("--eps-r", o->eps_r, "PBSC: switch only when |r − rσ| ≤ εr")->check(CLI::NonNegativeNumber);
  cmd->add_option("--separation", o->separation, "PBSC: separation D of condition (28)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--realism", o->realism, "emulate a real robot (Sec. V-D) with the spec's simulation.realism values");
  cmd->add_flag("--no-realism", o->no_realism, "ideal plant and sensing even if the spec has simulation.realism");
  for (const auto& [flag, help] : std::vector<std::pair<std::string, std::string>>{
           {"param-spread", "plant parameters scaled by 1 + U(-x, x) (controller keeps nominal values)"},
           {"noise-s", "Gaussian noise σ on the measured s"},
           {"noise-r", "Gaussian noise σ on the measured r"},
           {"quantum-s", "quantisation step of the measured s"},
           {"quantum-r", "quantisation step of the measured r"},
           {"velocity-filter", "low-pass cut-off [Hz] on differentiated poses"},
           {"u-max", "input saturation |u| ≤ x"},
           {"coulomb", "Coulomb friction on each actuator, in input units"}})
    cmd->add_option_function<double>(
           "--" + flag, [o, flag](double v) { o->realism_values[flag] = v; }, help)
        ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", o->seed, "seed of the noise and parameter draws (realism)")->check(CLI::PositiveNumber);
  cmd->add_option("--monte-carlo", o->monte_carlo,
                  "run N seeds with realism; writes <system>-<controller>-montecarlo.json")
      ->check(CLI::Range(1, 10000));
  for (const auto& [flag, help] : std::vector<std::pair<std::string, std::string>>{
           {"mc-box-s", "Monte Carlo: s(0) uniform in s0 ± x per coordinate (default 0.1)"},
           {"mc-box-r", "Monte Carlo: r(0) uniform in r0 ± x per coordinate (default 0.2)"},
           {"mc-position-tol", "Monte Carlo success: final position error ≤ x (default 0.02, units of s)"},
           {"mc-heading-tol", "Monte Carlo success: every final shape error ≤ x rad (default 0.0873, 5°)"}})
    cmd->add_option_function<double>(
           "--" + flag, [o, flag](double v) { o->monte_carlo_values[flag] = v; }, help)
        ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", o->out, "output directory (default: out)");
  cmd->add_flag("--no-plot", o->no_plot, "skip the PNG plot");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress output");
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    const Generated g = generate_system(o->spec);
    kainjow::mustache::data data;
    data.set("version", PCDGEN_VERSION);
    data.set("system", g.model.system);
    data.set("spec_hash", g.spec_hash);
    const std::string main_source =
        render_template("simulate_main.cpp.mustache", data, {"version", "system", "spec_hash"});
    const SimulatorBuild build = build_simulator(g.model.system, g.files, main_source);
    if (!o->quiet)
      std::cerr << (build.cached ? "pcdgen: simulator from cache: " : "pcdgen: compiled simulator: ") << build.binary
                << "\n";

    fs::create_directories(o->out);
    const std::string stem = (fs::path(o->out) / (g.model.system + "-" + o->controller)).string();
    const std::string csv = stem + ".csv", json = stem + ".json", png = stem + ".png";
    const std::string tmp = "." + std::to_string(::getpid()) + ".tmp";
    std::string realism_args;
    if (o->realism) realism_args += " --realism";
    if (o->no_realism) realism_args += " --no-realism";
    for (const auto& [flag, value] : o->realism_values) realism_args += fmt::format(" --{} {:.17g}", flag, value);
    if (o->seed > 0) realism_args += fmt::format(" --seed {}", o->seed);
    if (o->monte_carlo > 0) {
      const std::string mc = stem + "-montecarlo.json";
      std::string command = quote(build.binary) + " --controller " + o->controller + realism_args +
                            fmt::format(" --monte-carlo {} --json ", o->monte_carlo) + quote(mc + tmp);
      if (o->t_final > 0) command += fmt::format(" --t-final {:.17g}", o->t_final);
      for (const auto& [flag, value] : o->monte_carlo_values) command += fmt::format(" --{} {:.17g}", flag, value);
      if (o->quiet) command += " --quiet";
      const int code = std::system(command.c_str());
      if (!(WIFEXITED(code) && WEXITSTATUS(code) == 0)) {
        fs::remove(mc + tmp);
        throw std::runtime_error("the Monte Carlo run failed: " + command);
      }
      fs::rename(mc + tmp, mc);
      std::ifstream in(mc);
      const nlohmann::json r = nlohmann::json::parse(in);
      std::cout << fmt::format(
          "{} {} Monte Carlo over {} runs: stopped {:.0f}%, success {:.0f}% (position ≤ {:.4g}, shape ≤ {:.4g} rad); "
          "position error median {:.4g}, p90 {:.4g}, worst {:.4g}\nwrote {}\n",
          g.model.system, o->controller, r["count"].get<int>(), 100 * r["stop_rate"].get<double>(),
          100 * r["success_rate"].get<double>(), r["success_rule"]["position_tolerance"].get<double>(),
          r["success_rule"]["heading_tolerance_rad"].get<double>(), r["error_s_final"]["median"].get<double>(),
          r["error_s_final"]["p90"].get<double>(), r["error_s_final"]["worst"].get<double>(), mc);
      return 0;
    }
    std::string command = quote(build.binary) + " --controller " + o->controller + realism_args + " --csv " +
                          quote(csv + tmp) + " --json " + quote(json + tmp);
    auto option = [&](const char* flag, double v, bool given) {
      if (given) command += fmt::format(" {} {:.17g}", flag, v);
    };
    option("--t-final", o->t_final, o->t_final > 0);
    option("--dt", o->dt, o->dt > 0);
    option("--rate", o->rate, o->rate > 0);
    option("--delta-m", o->delta_m, o->delta_m >= 0);
    option("--eps-v", o->eps_v, o->eps_v >= 0);
    option("--eps-r", o->eps_r, o->eps_r >= 0);
    option("--separation", o->separation, o->separation >= 0);
    if (o->quiet) command += " --quiet";
    const int code = std::system(command.c_str());
    const int status = WIFEXITED(code) ? WEXITSTATUS(code) : 128;
    if (status != 0 && status != 4) {
      fs::remove(csv + tmp);
      fs::remove(json + tmp);
      throw std::runtime_error(fmt::format("the simulator failed (exit {}): {}", status, command));
    }
    fs::rename(csv + tmp, csv);
    fs::rename(json + tmp, json);
    std::ifstream in(json);
    const nlohmann::json summary = nlohmann::json::parse(in);
    if (!o->no_plot) {
      PlotRequest plot{csv,
                       png,
                       fmt::format("{} — {}", g.model.system, o->controller == "pbvc" ? "PBVC" : "PBSC"),
                       names(g.model.s),
                       names(g.model.r),
                       summary["t_stop"].is_null() ? -1.0 : summary["t_stop"].get<double>(),
                       names(g.model.inputs)};
      std::string error;
      if (!run_gnuplot(gnuplot_script(plot), error)) std::cerr << "pcdgen: warning: no plot: " << error << "\n";
    }
    std::cout << fmt::format(
        "{} {}: converged = {}, t_stop = {}, phi_s = {:.4g}, error = {:.4g}\n", g.model.system, o->controller,
        summary["converged"].get<bool>() ? "yes" : "no",
        summary["t_stop"].is_null() ? std::string("-") : fmt::format("{:.3f} s", summary["t_stop"].get<double>()),
        summary["phi_s_final"].get<double>(), summary["error_final"].get<double>());
    std::cout << "wrote " << csv << ", " << json << (o->no_plot ? "" : ", " + png) << "\n";
    if (summary["status"] != "ok") {
      std::cerr << "pcdgen: simulation stopped: " << summary["status"].get<std::string>() << "\n";
      return 4;
    }
    return 0;
  };
}

}  // namespace pcdgen::cli
