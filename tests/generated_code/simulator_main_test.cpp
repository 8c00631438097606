// The simulator program of the runtime (runtime/pcdgen/simulator_main.hpp) on the committed
// vertical coin: its command line (defaults from the generated model, every option, the usage
// errors), its JSON (escaped, non-finite numbers as null, keys in order, consistent with the CSV
// it writes beside it) and its exit status.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <pcdgen/simulator_main.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "vertical_coin/vertical_coin.hpp"

namespace {

using Coin = pcdgen_sys_vertical_coin::Model;

std::string parse(std::vector<const char*> args, pcdgen::SimulatorCommand& c) {
  args.insert(args.begin(), "simulate");
  return pcdgen::parse_simulator_command(static_cast<int>(args.size()), args.data(), c);
}

// A private scratch directory for the files one test writes.
struct Scratch {
  std::string dir;
  Scratch() {
    char name[] = "/tmp/pcdgen-simulator-main-XXXXXX";
    dir = ::mkdtemp(name) ? name : "";
  }
  ~Scratch() {
    std::error_code ec;
    if (!dir.empty()) std::filesystem::remove_all(dir, ec);
  }
  std::string path(const std::string& name) const { return dir + "/" + name; }
};

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int run(std::vector<const char*> args) {
  args.insert(args.begin(), "simulate");
  std::vector<char*> argv;
  for (const char* a : args) argv.push_back(const_cast<char*>(a));
  return pcdgen::simulator_main<Coin>(static_cast<int>(argv.size()), argv.data());
}

TEST(SimulatorOptions, DefaultsAreTheGeneratedModels) {
  const pcdgen::SimulatorCommand c = pcdgen::default_simulator_command<Coin>();
  EXPECT_EQ(c.settings.t_final, Coin::default_t_final);
  EXPECT_EQ(c.settings.dt, Coin::default_dt);
  const Coin::Gains G;
  EXPECT_EQ(c.settings.pbsc.delta_m, G.pbsc_thresholds.delta_m);
  EXPECT_EQ(c.settings.pbsc.eps_v, G.pbsc_thresholds.eps_v);
  EXPECT_EQ(c.settings.pbsc.separation, G.pbsc_thresholds.separation);
  EXPECT_EQ(c.settings.realism.enabled, Coin::realism.enabled);
  EXPECT_TRUE(c.monte_carlo.runs == 0 && c.csv_path.empty() && c.json_path.empty());
}

TEST(SimulatorOptions, EveryKindOfOptionIsRead) {
  pcdgen::SimulatorCommand c = pcdgen::default_simulator_command<Coin>();
  ASSERT_EQ(parse({"--controller", "pbsc",      "--t-final",   "3",        "--rate",
                   "50",           "--delta-m", "0.2",         "--eps-dr", "0.3",
                   "--separation", "0.7",       "--no-settle", "--u-max",  "0",
                   "--noise-s",    "0.01",      "--seed",      "7",        "--divergence-bound",
                   "inf",          "--csv",     "a.csv",       "--json",   "a.json",
                   "--quiet"},
                  c),
            "");
  EXPECT_EQ(c.settings.controller, pcdgen::Controller::pbsc);
  EXPECT_EQ(c.settings.t_final, 3);
  EXPECT_DOUBLE_EQ(c.settings.control_period, 1.0 / 50);
  EXPECT_EQ(c.settings.pbsc.delta_m, 0.2);
  EXPECT_EQ(c.settings.pbsc.eps_dr, 0.3);
  EXPECT_EQ(c.settings.pbsc.separation, 0.7);
  EXPECT_FALSE(c.settings.pbsc.settle);
  EXPECT_TRUE(std::isinf(c.settings.realism.u_max));  // 0: no saturation, as in a spec
  EXPECT_EQ(c.settings.realism.noise_s, 0.01);
  EXPECT_TRUE(c.settings.realism.enabled);  // any realism value turns realism on
  EXPECT_EQ(c.settings.realism.seed, 7u);
  EXPECT_TRUE(std::isinf(c.settings.divergence_bound));
  EXPECT_EQ(c.csv_path, "a.csv");
  EXPECT_EQ(c.json_path, "a.json");
  EXPECT_TRUE(c.quiet);
}

// The cancellation baseline of eq. (32) is the third controller; it runs with PBVC's gains.
TEST(SimulatorOptions, CancellationIsAController) {
  pcdgen::SimulatorCommand c = pcdgen::default_simulator_command<Coin>();
  ASSERT_EQ(parse({"--controller", "cancellation"}, c), "");
  EXPECT_EQ(c.settings.controller, pcdgen::Controller::cancellation);
  EXPECT_EQ(c.controller, "cancellation");
  EXPECT_EQ(pcdgen::gain_set(pcdgen::Controller::cancellation), pcdgen::gain_set(pcdgen::Controller::pbvc));
}

TEST(SimulatorOptions, UsageErrorsSayWhat) {
  const std::vector<std::pair<std::vector<const char*>, std::string>> cases = {
      {{"--frobnicate"}, "unknown option '--frobnicate'"},
      {{"--t-final"}, "--t-final needs a value"},
      {{"--t-final", "soon"}, "--t-final needs a number, got 'soon'"},
      {{"--controller", "pid"}, "--controller is pbvc, pbsc, cancellation, adaptive-pbvc or robust-pbsc, not 'pid'"},
      {{"--inertia-error", "1"}, "--inertia-error needs a finite number ≥ 0 and < 1, got '1'"},
      {{"--sliding-layer", "0"}, "--sliding-layer needs a finite number > 0, got '0'"},
      {{"--t-final", "-1"}, "--t-final needs a finite number > 0, got '-1'"},
      {{"--divergence-bound", "0"}, "--divergence-bound needs a number > 0, or inf, got '0'"},
      {{"--delta-m", "nan"}, "--delta-m needs a finite number ≥ 0, got 'nan'"},
      {{"--t-final", "1e20"}, "t_final / control period gives 1e+23 samples, more than the limit of 1e+09"},
      {{"--json"}, "--json needs a value"},
      {{"t-final", "3"}, "unknown option 't-final'"},
      {{"--monte-carlo", "1e20"}, "--monte-carlo needs a whole number from 0 to 1000000, got '1e20'"},
      {{"--seed", "-1"}, "--seed needs a whole number from 0 to 4294967295"},
      {{"--seed", "nan"}, "--seed needs a whole number"},
  };
  for (const auto& [args, message] : cases) {
    pcdgen::SimulatorCommand c = pcdgen::default_simulator_command<Coin>();
    EXPECT_NE(parse(args, c).find(message), std::string::npos) << args[0] << ": " << parse(args, c);
  }
  EXPECT_EQ(run({"--frobnicate"}), 2);
}

// Every number option against what its documentation (docs/cli.md) says it takes, written out
// here: NaN, ±∞, negative, zero, small, one and huge values, each accepted or refused as stated.
TEST(SimulatorOptions, EveryNumberOptionTakesWhatItsDocumentationSays) {
  enum Kind { positive, non_negative, positive_or_inf, non_negative_or_inf, unit_interval, any_finite };
  const std::vector<std::pair<std::string, Kind>> options = {
      {"t-final", positive},
      {"dt", positive},
      {"rate", positive},
      {"separation", non_negative},
      {"mc-box-s", non_negative},
      {"mc-box-r", non_negative},
      {"mc-position-tol", non_negative_or_inf},
      {"mc-heading-tol", non_negative},
      {"divergence-bound", positive_or_inf},
      {"constraint-tol", non_negative_or_inf},
      {"inertia-error", unit_interval},
      {"adaptation-gain", non_negative},
      {"sliding-gain", any_finite},
      {"sliding-layer", positive},
      {"stop-phi", positive},
      {"delta-m", non_negative},
      {"eps-v", non_negative},
      {"eps-r", non_negative},
      {"eps-dr", non_negative},
      {"param-spread", non_negative},
      {"noise-s", non_negative},
      {"noise-r", non_negative},
      {"quantum-s", non_negative},
      {"quantum-r", non_negative},
      {"velocity-filter", non_negative},
      {"u-max", non_negative_or_inf},
      {"coulomb", non_negative},
  };
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const auto expected = [&](Kind k, double v) {
    if (std::isnan(v)) return false;
    switch (k) {
      case positive:
        return v > 0 && v < inf;
      case non_negative:
        return v >= 0 && v < inf;
      case positive_or_inf:
        return v > 0;
      case non_negative_or_inf:
        return v >= 0;
      case unit_interval:
        return v >= 0 && v < 1;
      case any_finite:
        return std::isfinite(v);
    }
    return false;
  };
  const std::vector<std::pair<const char*, double>> values = {
      {"nan", nan}, {"-nan", nan},  {"inf", inf}, {"-inf", -inf}, {"-1", -1},      {"-0.5", -0.5},
      {"0", 0},     {"1e-3", 1e-3}, {"0.5", 0.5}, {"1", 1},       {"1e300", 1e300}};
  for (const auto& [flag, kind] : options) {
    // The run-length checks combine t-final, dt and rate; they are kept out of the way here by a
    // short run with samples at every step.
    const bool timing = flag == "t-final" || flag == "dt" || flag == "rate";
    for (const auto& [text, v] : values) {
      pcdgen::SimulatorCommand c = pcdgen::default_simulator_command<Coin>();
      const std::string option = "--" + flag;
      std::vector<const char*> args = {option.c_str(), text};
      if (!timing) args.insert(args.end(), {"--t-final", "1"});
      const std::string error = parse(args, c);
      const bool refused_by_rule = error.rfind(option + " needs", 0) == 0;
      const bool refused_by_length = error.find("samples, more than") != std::string::npos ||
                                     error.find("steps per sample, more than") != std::string::npos;
      EXPECT_NE(error.rfind("unknown option", 0), 0u) << option;
      if (expected(kind, v))
        EXPECT_TRUE(error.empty() || (timing && refused_by_length)) << option << " " << text << ": " << error;
      else
        EXPECT_TRUE(refused_by_rule) << option << " " << text << ": " << (error.empty() ? "accepted" : error);
    }
  }
}

TEST(SimulatorOptions, TheRunLengthIsBoundedBeforeAnythingIsAllocated) {
  const std::vector<std::pair<std::vector<const char*>, std::string>> cases = {
      {{"--t-final", "1e300"}, "samples, more than the limit of 1e+09"},
      {{"--rate", "1e300"}, "samples, more than the limit of 1e+09"},
      {{"--dt", "1e-300"}, "samples, more than the limit of 1e+09"},
      {{"--t-final", "1e7", "--rate", "1e-6", "--dt", "1e-3"}, "steps per sample, more than 1e+06"},
  };
  for (const auto& [args, message] : cases) {
    pcdgen::SimulatorCommand c = pcdgen::default_simulator_command<Coin>();
    EXPECT_NE(parse(args, c).find(message), std::string::npos) << args[1] << ": " << parse(args, c);
  }
  // 1e6 samples: within the bound.
  pcdgen::SimulatorCommand c = pcdgen::default_simulator_command<Coin>();
  EXPECT_EQ(parse({"--t-final", "1000", "--rate", "1000"}, c), "");
  // A direct caller of simulate() with such settings gets the same words, not an overflowed count.
  pcdgen::SimulationSettings bad = c.settings;
  bad.t_final = 1e300;
  const Coin::Params P;
  Coin::Gains G;
  pcdgen::State<Coin> x;
  ASSERT_TRUE(pcdgen::initial_state<Coin>(P, G, x));
  const pcdgen::CsvLogger<Coin> no_log(nullptr);
  EXPECT_THROW(pcdgen::simulate<Coin>(P, G, x, bad, no_log), std::invalid_argument);
  EXPECT_EQ(run({"--t-final", "1e20", "--quiet"}), 2);
}

// The last logged row of a run.
struct LastRow {
  pcdgen::SampleRow<Coin>* last;
  void header() const {}
  void row(const pcdgen::SampleRow<Coin>& r) const { *last = r; }
};

// A PBSC run cut short says why it had not stopped: its summary's conditions at the last state,
// checked here against that state (ṡ = Ds νs from S v, the shape's distance to its switching
// configuration, ṙ) and the thresholds; a run that stopped, and a PBVC run, have none.
TEST(SimulatorMain, AnUnfinishedPbscRunSaysWhichConditionFailed) {
  const Coin::Params P;
  Coin::Gains G;
  Coin::controller_gains(G, 1);
  pcdgen::SimulationSettings s;
  s.controller = pcdgen::Controller::pbsc;
  s.t_final = 3;
  s.pbsc = G.pbsc_thresholds;
  pcdgen::State<Coin> x;
  ASSERT_TRUE(pcdgen::initial_state<Coin>(P, G, x));
  pcdgen::SampleRow<Coin> last;
  const pcdgen::SimulationSummary summary = pcdgen::simulate<Coin>(P, G, x, s, LastRow{&last});
  ASSERT_FALSE(summary.converged);
  ASSERT_TRUE(summary.pbsc_unfinished);
  const pcdgen::SwitchEvent& f = summary.pbsc_final;
  Coin::Kinematics k;
  Coin::kinematics(P, last.q, k);
  pcdgen::Vec<Coin::n> dq;
  pcdgen::pattern_times(k.S, last.v, dq);
  EXPECT_NEAR(f.speed, dq.head<Coin::ns>().norm(), 1e-12);
  pcdgen::Vec<Coin::nr> r_sigma;
  Coin::switching_configuration(P, G, f.from, r_sigma);
  const double theta = last.q(3), to_sigma = std::remainder(theta - r_sigma(0), 2 * M_PI);
  EXPECT_NEAR(f.r_error, std::abs(to_sigma), 1e-12);
  EXPECT_NEAR(f.r_rate, std::abs(last.v(1)), 1e-15);
  EXPECT_EQ(f.slow, f.speed <= s.pbsc.eps_v);
  EXPECT_EQ(f.in_strip, f.distance <= s.pbsc.delta_m);
  EXPECT_FALSE(f.slow && f.in_strip && f.settled && f.separated && f.outside_level_set)
      << "every condition held, yet the run had not switched";
  EXPECT_EQ(pcdgen::summary_json<Coin>(summary, s, "pbsc")["pbsc_final"]["from"], f.from + 1);

  s.t_final = 25;  // the coin's PBSC stops at 17.9 s
  ASSERT_TRUE(pcdgen::initial_state<Coin>(P, G, x));
  const pcdgen::SimulationSummary stopped = pcdgen::simulate<Coin>(P, G, x, s, LastRow{&last});
  EXPECT_TRUE(stopped.converged);
  EXPECT_TRUE(pcdgen::summary_json<Coin>(stopped, s, "pbsc")["pbsc_final"].is_null());
  s.controller = pcdgen::Controller::pbvc;
  s.t_final = 1;
  ASSERT_TRUE(pcdgen::initial_state<Coin>(P, G, x));
  EXPECT_FALSE(pcdgen::simulate<Coin>(P, G, x, s, LastRow{&last}).pbsc_unfinished);
}

// A logger that takes the run's progress (simulation.hpp's LogsProgress) and counts its rows.
struct ProgressLog {
  struct Seen {
    std::vector<std::pair<double, int>> progress;  // (t, percent)
    int ends = 0, rows = 0;
  };
  Seen* seen;
  void header() const {}
  void row(const pcdgen::SampleRow<Coin>&) const { ++seen->rows; }
  void progress(const char* system, double t, double t_final, int percent) const {
    EXPECT_STREQ(system, Coin::name);
    EXPECT_EQ(t_final, 1.0);
    seen->progress.emplace_back(t, percent);
  }
  void progress_end() const { ++seen->ends; }
};

// Progress goes to the logger, once per whole percent of the samples, then one end; none when the
// settings ask for none; the run itself is the same either way. CsvLogger writes it to its stream.
TEST(SimulatorMain, ProgressGoesThroughTheLogger) {
  const Coin::Params P;
  Coin::Gains G;
  Coin::controller_gains(G, 0);
  pcdgen::SimulationSettings s;
  s.t_final = 1;
  s.dt = 1e-3;
  pcdgen::State<Coin> x;
  ASSERT_TRUE(pcdgen::initial_state<Coin>(P, G, x));
  ProgressLog::Seen quiet, told;
  const pcdgen::SimulationSummary a = pcdgen::simulate<Coin>(P, G, x, s, ProgressLog{&quiet});
  EXPECT_TRUE(quiet.progress.empty());
  EXPECT_EQ(quiet.ends, 0);
  s.progress = true;
  const pcdgen::SimulationSummary b = pcdgen::simulate<Coin>(P, G, x, s, ProgressLog{&told});
  EXPECT_EQ(told.ends, 1);
  EXPECT_EQ(told.rows, quiet.rows);
  EXPECT_EQ(a.phi_s_final, b.phi_s_final);
  const long samples = 1000;
  ASSERT_EQ(told.progress.size(), 101u);  // 0 % … 100 %, each once
  for (std::size_t i = 0; i < told.progress.size(); ++i) {
    const auto [t, percent] = told.progress[i];
    EXPECT_EQ(percent, static_cast<int>(i));
    const long k = std::lround(t / s.dt);
    EXPECT_EQ(percent, static_cast<int>(100.0 * k / samples)) << "at t = " << t;
    if (k > 0) {
      EXPECT_LT(static_cast<int>(100.0 * (k - 1) / samples), percent) << "the first sample of " << percent;
    }
  }
  std::FILE* stream = std::tmpfile();
  ASSERT_NE(stream, nullptr);
  pcdgen::simulate<Coin>(P, G, x, s, pcdgen::CsvLogger<Coin>(nullptr, stream));
  std::rewind(stream);
  std::string text;
  for (int ch; (ch = std::fgetc(stream)) != EOF;) text += static_cast<char>(ch);
  std::fclose(stream);
  EXPECT_NE(text.find(std::string("\r  ") + Coin::name + ": t = 1.00 / 1.00 s (100%)\n"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\r'), 101);
}

TEST(SimulatorMain, CancellationRunNamesItsController) {
  Scratch tmp;
  ASSERT_FALSE(tmp.dir.empty());
  const std::string json = tmp.path("coin.json");
  ASSERT_EQ(run({"--controller", "cancellation", "--t-final", "0.5", "--json", json.c_str(), "--quiet"}), 0);
  const pcdgen::Json s = pcdgen::Json::parse(read(json));
  EXPECT_EQ(s["controller"], "cancellation");
  EXPECT_EQ(s["status"], "ok");
}

TEST(SimulatorMain, OneRunWritesACsvAndASummaryThatAgree) {
  Scratch tmp;
  ASSERT_FALSE(tmp.dir.empty());
  const std::string csv = tmp.path("coin.csv"), json = tmp.path("coin.json");
  ASSERT_EQ(run({"--controller", "pbsc", "--t-final", "0.5", "--csv", csv.c_str(), "--json", json.c_str(), "--quiet"}),
            0);
  const pcdgen::Json s = pcdgen::Json::parse(read(json));
  EXPECT_EQ(s.begin().key(), "system");  // keys in the documented order
  EXPECT_EQ(s["system"], Coin::name);
  EXPECT_EQ(s["spec_hash"], Coin::spec_hash);
  EXPECT_EQ(s["controller"], "pbsc");
  EXPECT_EQ(s["status"], "ok");
  EXPECT_TRUE(s["fault"].is_null());
  EXPECT_NEAR(s["t_end"].get<double>(), 0.5, Coin::default_dt);
  // One CSV row per control sample (the control runs at every step here), after the header.
  std::istringstream rows(read(csv));
  int lines = 0;
  for (std::string line; std::getline(rows, line);) ++lines;
  EXPECT_EQ(lines - 1, s["samples"].get<int>());
  EXPECT_EQ(s["pbsc_thresholds"]["delta_m"].get<double>(), Coin::Gains{}.pbsc_thresholds.delta_m);
  ASSERT_EQ(s["inputs"].size(), static_cast<std::size_t>(Coin::ni));
  EXPECT_EQ(s["inputs"][0]["name"], Coin::input_names[0]);
  EXPECT_GT(s["inputs"][0]["peak_u_cmd"].get<double>(), 0);
}

TEST(SimulatorMain, AnOutputThatCannotBeWrittenExitsOne) {
  EXPECT_EQ(run({"--t-final", "0.01", "--json", "/nonexistent-dir/x.json", "--quiet"}), 1);
  EXPECT_EQ(run({"--t-final", "0.01", "--csv", "/nonexistent-dir/x.csv", "--quiet"}), 1);
}

TEST(SimulationJson, StringsAreEscapedAndNonFiniteNumbersAreNull) {
  pcdgen::SimulationSummary s;
  s.phi_s_final = std::numeric_limits<double>::quiet_NaN();
  s.kappa_s_final = std::numeric_limits<double>::infinity();
  pcdgen::SimulationSettings settings;
  const std::string hostile = "pb\"vc\\\n\x01";
  const std::string text = pcdgen::summary_json<Coin>(s, settings, hostile).dump(2);
  const pcdgen::Json back = pcdgen::Json::parse(text);
  EXPECT_EQ(back["controller"], hostile);
  EXPECT_TRUE(back["phi_s_final"].is_null());
  EXPECT_TRUE(back["kappa_s_final"].is_null());
  EXPECT_TRUE(back["t_stop"].is_null());  // never stopped
}

TEST(SimulationJson, MonteCarloRatesCountTheRuns) {
  std::vector<pcdgen::MonteCarloRun> runs(4);
  for (unsigned k = 0; k < runs.size(); ++k) {
    runs[k].seed = k + 1;
    runs[k].stopped = k != 3;
    runs[k].success = k < 2;
    runs[k].t_stop = runs[k].stopped ? 1.0 + k : -1;
    runs[k].error_s = 0.01 * (k + 1);
  }
  const pcdgen::Json j = pcdgen::monte_carlo_json<Coin>(runs, pcdgen::SimulationSettings{}, {}, "pbvc");
  EXPECT_EQ(j["count"], 4);
  EXPECT_DOUBLE_EQ(j["stop_rate"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(j["success_rate"].get<double>(), 0.5);
  ASSERT_EQ(j["runs"].size(), 4u);
  EXPECT_EQ(j["runs"][2]["seed"], 3);
  EXPECT_DOUBLE_EQ(j["t_stop"]["median"].get<double>(), 2.0);  // of the three stopped runs: 1, 2, 3
  EXPECT_DOUBLE_EQ(j["error_s_final"]["worst"].get<double>(), 0.04);
}

}  // namespace

// Every number of a CSV row reads back (strtod) to the double that was logged, bit for bit:
// values whose 10-digit forms lose bits (0.1 + 0.2, 1/3, π·1e-7, the least subnormal, the largest
// double), signed zero, and the non-finite values, in every kind of column.
TEST(CsvLogger, EveryNumberReadsBackBitForBit) {
  const double awkward[] = {0.1 + 0.2,
                            1.0 / 3.0,
                            3.141592653589793e-7,
                            -2.5e-7,
                            std::numeric_limits<double>::denorm_min(),
                            std::numeric_limits<double>::max(),
                            -0.0,
                            123456789.12345678,
                            std::numeric_limits<double>::infinity()};
  constexpr int count = sizeof awkward / sizeof awkward[0];
  pcdgen::SampleRow<Coin> r{};
  std::vector<double> logged;
  int k = 0;
  auto next = [&] { return awkward[k++ % count]; };
  r.t = next(), logged.push_back(r.t);
  auto fill = [&](auto& v) {
    for (int i = 0; i < v.size(); ++i) v(i) = next(), logged.push_back(v(i));
  };
  fill(r.q), fill(r.dq);
  for (int i = 0; i < Coin::nu; ++i) r.v(i) = next(), logged.push_back(r.v(i));  // the CSV has νs of v
  r.m.phi_s = next(), r.m.kappa_s = next(), r.m.V_s = next();
  logged.insert(logged.end(), {r.m.phi_s, r.m.kappa_s, r.m.V_s});
  r.sigma = 2;
  logged.push_back(2);
  fill(r.c.us), fill(r.c.ur), fill(r.tau), fill(r.c.u), fill(r.u_cmd), fill(r.omega);
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  const pcdgen::CsvLogger<Coin> log(f);
  log.row(r);
  std::rewind(f);
  char line[8192];
  ASSERT_NE(std::fgets(line, sizeof line, f), nullptr);
  std::fclose(f);
  std::vector<double> read;
  for (char* p = line; *p && *p != '\n';) {
    char* end = nullptr;
    read.push_back(std::strtod(p, &end));
    ASSERT_NE(end, p) << "not a number at: " << p;
    p = *end == ',' ? end + 1 : end;
  }
  ASSERT_EQ(read.size(), logged.size()) << line;
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(std::memcmp(&read[i], &logged[i], sizeof(double)), 0)
        << "column " << i << ": logged " << logged[i] << ", read back " << read[i] << " from " << line;
  }
}

namespace {

// --gain, --stop-phi and --mc-first-seed (what `pcdgen tune` passes): each value lands in the
// field it names, on top of the spec's, and a wrong name, entry or number is refused.
TEST(SimulatorOptions, GainsStopLevelAndFirstSeedReplaceTheSpecs) {
  pcdgen::SimulatorCommand c = pcdgen::default_simulator_command<Coin>();
  ASSERT_EQ(parse({"--gain", "ks=12.5", "--gain", "bs=3", "--gain", "kp.0=7", "--gain", "w=-1.5", "--stop-phi", "0.25",
                   "--monte-carlo", "2", "--mc-first-seed", "9"},
                  c),
            "");
  Coin::Gains G;
  const Coin::Gains spec;
  ASSERT_EQ(pcdgen::apply_gains<Coin>(c, G), "");
  EXPECT_EQ(G.g_ks, 12.5);
  EXPECT_EQ(G.g_w, -1.5);
  EXPECT_EQ(G.bs[0], 3.0);
  EXPECT_EQ(G.kp[0], 7.0);
  EXPECT_EQ(G.kd[0], spec.kd[0]);
  EXPECT_EQ(G.pbvc_stop.phi, 0.25);
  EXPECT_EQ(G.pbsc_stop.phi, spec.pbsc_stop.phi);  // the PBVC run's level only
  EXPECT_EQ(c.first_seed, 9);
  const std::vector<std::pair<std::vector<const char*>, std::string>> refused = {
      {{"--gain", "frob=1"}, "'frob' is not a gain of vertical_coin"},
      {{"--gain", "kp.1=1"}, "kp has entries 0 to 0"},
      {{"--gain", "bs=-1"}, "--gain bs needs a number ≥ 0"},
  };
  for (const auto& [args, message] : refused) {
    pcdgen::SimulatorCommand k = pcdgen::default_simulator_command<Coin>();
    ASSERT_EQ(parse(args, k), "");
    Coin::Gains H;
    EXPECT_NE(pcdgen::apply_gains<Coin>(k, H).find(message), std::string::npos) << args[1];
  }
  for (const auto& args : std::vector<std::vector<const char*>>{{"--gain", "ks=nan"},
                                                                {"--gain", "=3"},
                                                                {"--gain", "ks"},
                                                                {"--stop-phi", "0"},
                                                                {"--monte-carlo", "2", "--mc-first-seed", "0"},
                                                                {"--mc-first-seed", "1.5"}}) {
    pcdgen::SimulatorCommand k = pcdgen::default_simulator_command<Coin>();
    EXPECT_NE(parse(args, k), "") << args[0] << " " << args[1];
  }
}

}  // namespace
