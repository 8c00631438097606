// Bad-input tests: the real pcdgen binary on a corpus of small broken spec files
// (tests/bad_input/specs/*.yaml, each a minimal variant of the vertical coin).
//
// For every case the binary must
//   - exit with status 1 (not 0, not a crash, not the generic status 3),
//   - print as the first line of stderr  SPEC:LINE:COL: error: ...  where LINE:COL is the exact
//     1-based position of the offending token, read off the spec file by hand and written below,
//   - mention the expected key phrase(s) in stderr,
//   - leave neither the --json nor the --markdown output file behind.
// The expected values are constants; nothing is derived from the program's output.
// Test suite names all contain "bad_input" so that `ctest -R bad_input` selects them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../../bench/formation_spec.hpp"
#include "io/budget.hpp"
#include "io/text.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kSourceDir = PCDGEN_SOURCE_DIR;
const std::string kBinary = PCDGEN_BINARY;
const std::string kSpecDir = kSourceDir + "/tests/bad_input/specs/";

using pcdgen::shell_quote;

std::string read_text(const fs::path& p) { return pcdgen::read_file(p.string()).value_or(""); }  // "" if absent

// A fresh temporary directory, removed with everything in it at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "pcdgen_bad_input_XXXXXX").string();
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if (!mkdtemp(buf.data())) throw std::runtime_error("mkdtemp failed");
    path_ = buf.data();
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct RunResult {
  bool exited = false;  // terminated normally (not by a signal)
  int exit_code = -1;   // valid if exited
  int signal = 0;       // valid if !exited
  std::string err;      // all of stderr
  std::string first_line;
  bool json_exists = false, markdown_exists = false;
  std::uintmax_t json_size = 0, markdown_size = 0;
};

// Runs `pcdgen analyze SPEC --json DIR/out.json --markdown DIR/out.md` with stdout and stderr
// captured to files in DIR.
// `extra` is appended to the command line as it is (options, or a redirection of standard input).
RunResult analyze(const std::string& spec, const TempDir& dir, const std::string& extra = "") {
  const fs::path json = dir.path() / "out.json", markdown = dir.path() / "out.md";
  const fs::path out = dir.path() / "stdout.txt", err = dir.path() / "stderr.txt";
  const std::string command = shell_quote(kBinary) + " analyze " + shell_quote(spec) + " --json " +
                              shell_quote(json.string()) + " --markdown " + shell_quote(markdown.string()) + " " +
                              extra + " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string());
  const int status = std::system(command.c_str());
  RunResult r;
  if (status == -1) {
    ADD_FAILURE() << "could not run: " << command;
    return r;
  }
  if (WIFEXITED(status)) {
    r.exited = true;
    r.exit_code = WEXITSTATUS(status);
    // A shell reports a child killed by signal N as exit status 128 + N.
    if (r.exit_code > 128) r.exited = false, r.signal = r.exit_code - 128;
  } else if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
  }
  r.err = read_text(err);
  r.first_line = r.err.substr(0, r.err.find('\n'));
  r.json_exists = fs::exists(json);
  r.markdown_exists = fs::exists(markdown);
  if (r.json_exists) r.json_size = fs::file_size(json);
  if (r.markdown_exists) r.markdown_size = fs::file_size(markdown);
  return r;
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

void expect_rejected(const RunResult& r, const std::string& spec, const std::string& prefix,
                     const std::vector<std::string>& phrases) {
  EXPECT_TRUE(r.exited) << "pcdgen was killed by signal " << r.signal << " on " << spec << "\nstderr:\n" << r.err;
  if (r.exited) {
    EXPECT_EQ(r.exit_code, 1) << "wrong exit status on " << spec << "\nstderr:\n" << r.err;
  }
  EXPECT_TRUE(starts_with(r.first_line, prefix))
      << "first line of stderr does not start with the expected location\n  expected prefix: " << prefix
      << "\n  first line:      " << r.first_line;
  // One diagnostic per line: every line of stderr is a located error about this spec.
  std::istringstream lines(r.err);
  for (std::string line; std::getline(lines, line);)
    EXPECT_TRUE(starts_with(line, spec + ":"))
        << "stderr line is not a diagnostic for " << spec << ": \"" << line << "\"\nstderr:\n"
        << r.err;
  for (const auto& phrase : phrases)
    EXPECT_NE(r.err.find(phrase), std::string::npos) << "stderr does not mention \"" << phrase << "\"\nstderr:\n"
                                                     << r.err;
  EXPECT_FALSE(r.json_exists) << "a JSON report was written for the bad spec " << spec;
  EXPECT_FALSE(r.markdown_exists) << "a Markdown report was written for the bad spec " << spec;
}

struct BadSpec {
  const char* name;  // specs/<name>.yaml
  int line, column;  // exact 1-based position of the offending token
  std::vector<std::string> phrases;
};

void PrintTo(const BadSpec& c, std::ostream* os) { *os << c.name; }

class bad_input : public ::testing::TestWithParam<BadSpec> {};

TEST_P(bad_input, RejectedAtTheOffendingToken) {
  const BadSpec& c = GetParam();
  const std::string spec = kSpecDir + c.name + ".yaml";
  ASSERT_TRUE(fs::exists(spec)) << spec;
  TempDir dir;
  const RunResult r = analyze(spec, dir);
  expect_rejected(r, spec,
                  spec + ":" + std::to_string(c.line) + ":" + std::to_string(c.column) + ": error:", c.phrases);
}

// clang-format off
const BadSpec kCases[] = {
    // YAML itself: '}' closes the flow list '[x, y, phi' (line 5, column 16).
    {"yaml_syntax_error", 5, 16, {"YAML syntax error"}},
    // Unknown keys, at the key.
    {"unknown_top_level_key", 3, 1, {"unknown key 'desciption'", "did you mean 'description'"}},
    {"unknown_nested_key", 7, 3, {"unknown key 'q' in 'coordinates'"}},
    // Wrong types, at the value.
    {"wrong_type_coordinates_scalar", 5, 6, {"'coordinates.s' must be a list"}},
    {"wrong_type_parameter_value", 6, 7, {"'parameters.Ih' must be a finite number", "heavy"}},
    {"wrong_type_parameter_map_value", 6, 15, {"'parameters.Ih.value' must be a finite number"}},
    // Undefined symbols, at the symbol's first character.
    {"undefined_symbol", 7, 50, {"undefined symbol 'Ix'"}},
    {"undefined_symbol_in_constraint", 10, 10, {"undefined symbol 'R'"}},
    {"undefined_symbol_quoted", 7, 51, {"undefined symbol 'Ix'"}},
    {"undefined_symbol_multiline", 8, 5, {"undefined symbol 'Ix'"}},      // 2nd line of a plain scalar
    {"undefined_symbol_block_scalar", 8, 36, {"undefined symbol 'Ix'"}},  // inside a '|' block scalar
    // Expression syntax, at the offending character.
    {"unbalanced_parenthesis", 7, 21, {"unbalanced '('"}},
    {"stray_operator", 9, 10, {"unexpected '*'"}},
    {"stray_closing_parenthesis", 9, 24, {"unexpected ')'"}},
    {"unknown_function", 9, 14, {"unknown function 'cosine'"}},
    // Names declared twice, at the second declaration.
    {"parameter_declared_twice", 7, 3, {"parameter 'm' is declared twice"}},
    {"coordinate_in_s_and_r", 6, 14, {"'phi' is listed in both coordinates.s and coordinates.r"}},
    // A declared angle: a shape coordinate, in whose dynamics M, As, τ, V are 2π-periodic.
    {"angle_not_a_shape_coordinate", 7, 19, {"'coordinates.angles' names 'phi', which is not a shape coordinate"}},
    {"angle_not_periodic", 8, 12, {"'theta' is declared an angle", "V = ", "not 2π-periodic"}},
    // A per-agent name without its agent's index, where the stacked system is meant.
    {"actuator_current_limit_alone", 15, 69, {"'actuation.actuators.u_roll.current_limit' needs stall_current"}},
    // control.free: only a shape coordinate the s-dynamics do not see, and with no value given.
    {"free_enters_constraint", 16, 10, {"control.free: 'theta' enters As[1,3]", "give it a target instead"}},
    {"free_with_target", 16, 10, {"control.free: 'psi' is also given a value in control.target"}},
    // A controller's own bs, kp, kd: the list at its length, a value at itself, a scalar at its key.
    {"controller_gain_list_length", 18, 17, {"control.pbvc.gains.kp has 3 values; it needs 2"}},
    {"controller_gain_not_positive", 18, 21, {"control.pbvc.gains.kd must be positive (got 0)"}},
    {"controller_gain_scalar_not_positive", 18, 13, {"control.pbsc.gains.bs must be positive (got -1)"}},
    {"agent_name_unstacked", 14, 17, {"undefined symbol 'm'", "the stacked names are m1 … m2"}},
    {"parameter_named_like_coordinate", 5, 7, {"'x' is declared twice"}},
    // A velocity d<name> with no coordinate <name>, at the velocity.
    {"velocity_of_no_coordinate", 10, 25, {"undefined symbol 'dz'", "a velocity that matches no coordinate"}},
    // Structural errors of a whole expression, at the start of that expression.
    {"constraint_not_linear", 9, 5, {"constraint 1 is not linear in the velocities"}},
    {"kinetic_energy_linear_term", 7, 17, {"kinetic energy is not quadratic in the velocities", "degree 1"}},
    {"kinetic_energy_no_velocity_term", 7, 17, {"kinetic energy is not quadratic in the velocities",
                                                "does not involve the velocities"}},
    {"singular_inertia", 7, 17, {"M is singular"}},
    {"indefinite_inertia", 7, 17, {"M is not positive definite"}},
    {"inertia_depends_on_s", 7, 17, {"depends on"}},
    {"inertia_matrix_entry_depends_on_s", 10, 9, {"M depends on the constrained coordinate x", "entry M[y,y]"}},
    {"constraint_depends_on_s", 10, 5, {"constraint 2 depends on the constrained coordinate x"}},
    // Modulo the trigonometric identities the coefficient is −ρ sin φ sin θ: still φ-dependent.
    {"constraint_depends_on_s_modulo_identities", 11, 5, {"constraint 2 depends on the constrained coordinate phi"}},
    {"constraint_involves_dr", 10, 5, {"involves the velocity dtheta of shape coordinate theta"}},
    {"dependent_rows_repeated", 10, 5, {"constraint rows are dependent", "row 2"}},
    {"dependent_rows_multiple", 11, 5, {"constraint rows are dependent", "row 3"}},
    {"empty_null_space", 9, 5, {"null space of the constraint is empty"}},
    // Reserved or unsafe names, at the name.
    {"reserved_name_int", 3, 30, {"bad name 'int'", "reserved word"}},
    {"reserved_name_sin", 7, 3, {"bad name 'sin'", "reserved word"}},
    {"unsafe_name_double_underscore", 6, 7, {"bad name 'theta__r'", "reserved for generated code"}},
    // Missing required keys, at the mapping that lacks them.
    {"missing_required_key", 2, 1, {"missing required key 'constraints'"}},
    {"missing_coordinate_list", 5, 3, {"'coordinates' needs both 's'"}},
    // Expressions without a finite real value.
    {"log_of_zero", 7, 17, {"log"}},
    {"complex_inertia", 7, 17, {"real"}},
    {"number_out_of_range", 7, 17, {"finite"}},
    // The design block (pcdgen design), at the offending key or value.
    {"design_vary_not_in_profile", 21, 10, {"design.vary: 'ks' is not a gain of the PBVC profile",
                                            "gains in the profile: w"}},
    {"design_vary_empty_range", 21, 13, {"'design.vary.w' must have lower < upper"}},
    {"design_points_zero", 21, 11, {"'design.points' must be between 1 and 64"}},
    {"design_unknown_key", 21, 3, {"unknown key 'pionts' in 'design'", "did you mean 'points'?"}},
    // actuation.actuators, at the offending key or value (the input name for one that is not an input).
    // units, at the offending unit or name.
    {"units_bad_text", 14, 12, {"'units.x' = 'm; rm -rf /' is not accepted", "only letters, digits, spaces"}},
    {"units_unknown_name", 14, 15, {"units: 'z' is not a coordinate or input of the spec"}},
    {"units_angle_not_rad", 14, 22, {"'theta' is an angle (compared modulo 2π), so its unit is rad, not 'deg'"}},
    // traction, at the offending key, value or symbol.
    {"traction_unknown_key", 17, 27, {"unknown key 'forse' in 'traction.contacts.rim'", "allowed: force, mu, normal"}},
    {"traction_mu_zero", 15, 7, {"'traction.mu' = 0 is not a friction coefficient"}},
    {"traction_command_margin_above_one", 16, 19, {"'traction.command_margin' = 1.5 is not a fraction of μN in (0, 1]"}},
    {"traction_unknown_multiplier", 17, 44, {"undefined symbol 'lambda3'", "multipliers are lambda1 … lambda2"}},
    {"traction_normal_uses_input", 17, 19, {"traction.contacts.rim.normal may use the parameters and coordinates only"}},
    {"actuator_unknown_key", 15, 14, {"unknown key 'torque_limt' in 'actuation.actuators.u_roll'",
                                      "did you mean 'torque_limit'?"}},
    {"actuator_negative_torque_limit", 15, 28, {"'actuation.actuators.u_roll.torque_limit' must be positive"}},
    {"actuator_not_a_number", 15, 20, {"'actuation.actuators.u_steer.lag' must be a finite number, not 'fast'"}},
    {"actuator_negative_lag", 15, 20, {"'actuation.actuators.u_steer.lag' must not be negative"}},
    {"actuator_not_an_input", 16, 5, {"actuation.actuators: 'u_turn' is not an input (inputs: u_roll, u_steer)"}},
    {"actuator_delay_not_integer", 15, 21, {"'actuation.actuators.u_roll.delay' must be a whole number of control samples"}},
    {"actuator_delay_too_long", 15, 21, {"between 0 and 64"}},
    {"actuator_no_load_speed_alone", 15, 45, {"'actuation.actuators.u_roll.no_load_speed' needs a stall_torque"}},
    {"actuator_negative_rotor_inertia", 15, 65, {"'actuation.actuators.u_roll.rotor_inertia' must not be negative"}},
    {"actuator_rotor_inertia_not_a_number", 15, 45, {"'actuation.actuators.u_roll.rotor_inertia' must be a finite number"}},
    {"actuator_gear_efficiency_above_one", 15, 67, {"'actuation.actuators.u_roll.gear_efficiency' must be in (0, 1]"}},
    {"actuator_gear_efficiency_zero", 15, 67, {"'actuation.actuators.u_roll.gear_efficiency' must be positive"}},
    {"actuator_gear_efficiency_not_a_number", 15, 67,
     {"'actuation.actuators.u_roll.gear_efficiency' must be a finite number, not 'high'"}},
    {"actuator_gear_efficiency_alone", 15, 47, {"'actuation.actuators.u_roll.gear_efficiency' needs a stall_torque"}},
    {"actuator_not_a_mapping", 15, 13, {"'actuation.actuators.u_roll' must be a mapping, not a scalar"}},
    {"invalid_utf8", 3, 18, {"invalid UTF-8 byte 0xFF"}},
    {"parameter_subnormal", 3, 34, {"too close to zero to compute with"}},
    // Limits (docs/spec-format.md, "Limits"): each at the offending token, naming the limit and its override.
    {"exponent_too_large", 7, 50, {"exponent 1000000 is beyond the limit", "--limit exponent=N"}},
    {"exponent_computed_too_large", 7, 55, {"exponent 10000000 is beyond the limit", "--limit exponent=N"}},
    {"number_power_too_large", 7, 50, {"about 301029995 decimal digits", "--limit number-exponent=N"}},
    {"number_power_tower", 7, 50, {"about 369693099 decimal digits", "--limit number-exponent=N"}},
    {"expansion_too_large", 7, 17, {"terms once multiplied out", "--limit expanded-terms=N"}},
    {"angle_multiple_too_large", 7, 60, {"'sin' of the multiple 10000", "--limit angle-multiple=N"}},
    {"agents_too_many", 11, 17, {"'agents.count' = 1000000 is beyond the limit", "--limit agents=N"}},
    {"coordinates_too_many", 11, 9, {"the system has 4500 coordinates", "--limit coordinates=N"}},
    // GiNaC's exceptions, located at the expression (they were exit 3 without a position).
    {"undefined_after_simplification", 7, 17, {"the expression is undefined (division by zero after simplification)"}},
    {"undefined_at_parameter_values", 7, 17, {"undefined at the parameters' values (division by zero)"}},
    // control.obstacles (docs/obstacles.md): at the obstacle, the start's coordinate, the separation.
    {"obstacle_contains_goal", 20, 9, {"the goal lies in disc 1 of control.obstacles", "clearance there is -0.1 m"}},
    {"obstacle_contains_start", 21, 19, {"simulation.q0: a robot starts in disc 1", "clearance -0.2 m"}},
    // Without a simulation block the zero start has no line: the error is at the disc it violates.
    {"obstacle_contains_default_start", 20, 9, {"simulation.q0 (absent: the zero start): a robot starts in disc 1",
                                                "clearance -0.2 m"}},
    {"obstacle_polygon_not_convex", 20, 36, {"the polygon is not convex at vertex 3"}},
    {"obstacles_unknown_key", 19, 5, {"unknown key 'disks' in 'control.obstacles'"}},
    {"obstacle_radius_too_small", 20, 36, {"'control.obstacles.discs.radius' = 1e-310 is below 1e-6"}},
    {"obstacles_formation_within_separation", 24, 17, {"robots 1 and 2 0.25 m apart, within the separation 0.3 m"}},
    {"obstacles_robots_overlap_at_start", 26, 8, {"two robots start 0.2 m apart, within the separation 0.3 m"}},
    // A control character in a name is escaped: the diagnostic stays one line.
    {"name_with_newline", 3, 30, {"bad name 'I\\nh'"}},
};
// clang-format on

INSTANTIATE_TEST_SUITE_P(specs, bad_input, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<BadSpec>& info) { return std::string(info.param.name); });

// Symbolic blow-ups inside every spec limit: small constraint rows whose
// null-space basis, and the sums of squared minors that choosing it expands, would be polynomials
// of hundreds of thousands of terms. Each must be refused from an estimate at its first constraint
// row (line 9, column 5), before anything is expanded. The time budget is there so that a pcdgen
// that computes instead (the code before the estimate was still computing after 45 s on each, at up to 2.9 GB)
// fails on the budget's message within 30 s rather than hanging the suite; a refusal takes
// milliseconds, so the budget never decides a pass.
class bad_input_too_large : public ::testing::TestWithParam<BadSpec> {};

TEST_P(bad_input_too_large, RefusedFromTheEstimateAtTheConstraint) {
  const BadSpec& c = GetParam();
  const std::string spec = kSpecDir + c.name + ".yaml";
  ASSERT_TRUE(fs::exists(spec)) << spec;
  TempDir dir;
  const RunResult r = analyze(spec, dir, "--time-budget 30");
  expect_rejected(r, spec,
                  spec + ":" + std::to_string(c.line) + ":" + std::to_string(c.column) + ": error:", c.phrases);
  EXPECT_EQ(r.err.find("time budget"), std::string::npos) << r.err;
}

// clang-format off
const BadSpec kTooLarge[] = {
    {"null_space_too_large", 9, 5, {"too large: the null space of constraint rows 1, 2, 3 (3 rows on 5 constrained coordinates, entries of degree up to 4 in 4 variables)",
                                    "about 270725 terms once multiplied out", "the sum of squares of its maximal minors",
                                    "simplify the constraint (limit expanded-terms = 2000; raise it with --limit expanded-terms=N)"}},
    {"null_space_too_large_two_rows", 9, 5, {"the null space of constraint rows 1, 2 (2 rows on 5", "about 270725 terms"}},
    {"null_space_too_large_degree2", 9, 5, {"entries of degree up to 2 in 4 variables", "about 20475 terms"}},
    {"null_space_too_large_one_row", 9, 5, {"the null space of constraint row 1 (1 row on 5", "about 58905 terms"}},
    {"null_space_too_large_rational", 9, 5, {"entries of degree up to 6 in 4 variables", "about 814385 terms"}},
};
// clang-format on

INSTANTIATE_TEST_SUITE_P(specs, bad_input_too_large, ::testing::ValuesIn(kTooLarge),
                         [](const ::testing::TestParamInfo<BadSpec>& info) { return std::string(info.param.name); });

// The refusal is the limit's: raised past the estimate, the same spec is computed, which ends in
// its 2 s budget (the decomposition alone took over 30 s before the estimate existed), or, on a
// machine fast enough, in a report. Either way it is not refused.
TEST(bad_input_too_large_limit, RaisingTheLimitLetsTheComputationStart) {
  const std::string spec = kSpecDir + "null_space_too_large_degree2.yaml";
  TempDir dir;
  const RunResult r = analyze(spec, dir, "--limit expanded-terms=30000 --time-budget 2");
  EXPECT_TRUE(r.exited) << r.err;
  EXPECT_EQ(r.err.find("too large"), std::string::npos) << r.err;
  if (r.exit_code != 0) {
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("time budget of 2 s exceeded"), std::string::npos) << r.err;
    EXPECT_FALSE(r.json_exists || r.markdown_exists);
  }
}

TEST(bad_input_corpus, EverySpecFileHasACase) {
  std::vector<std::string> missing;
  for (const auto& entry : fs::directory_iterator(kSpecDir)) {
    if (entry.path().extension() != ".yaml") continue;
    bool found = false;
    for (const auto& c : kCases) found |= entry.path().stem() == c.name;
    for (const auto& c : kTooLarge) found |= entry.path().stem() == c.name;
    if (!found) missing.push_back(entry.path().filename().string());
  }
  EXPECT_TRUE(missing.empty()) << "spec files without a test case: " << ::testing::PrintToString(missing);
}

TEST(bad_input_file, MissingSpecFileIsNamed) {
  TempDir dir;
  const std::string spec = (dir.path() / "no_such_spec.yaml").string();
  const RunResult r = analyze(spec, dir);
  expect_rejected(r, spec, spec + ":", {"error:", "cannot open"});
}

// 100000 nested parentheses in the kinetic energy (generated; too big for the corpus). The spec is
// otherwise the vertical coin, so the only acceptable outcome is a located error on line 7 (the
// column depends on where the nesting limit is put), never a stack overflow.
TEST(bad_input_generated, DeeplyNestedExpression) {
  TempDir dir;
  const std::string spec = (dir.path() / "deeply_nested.yaml").string();
  {
    std::ofstream out(spec);
    out << "# Bad input: 100000 nested parentheses\n"
           "system: coin\n"
           "parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0}\n"
           "coordinates:\n"
           "  s: [x, y, phi]\n"
           "  r: [theta]\n"
           "kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*"
        << std::string(100000, '(') << "dtheta" << std::string(100000, ')')
        << "^2\n"
           "constraints:\n"
           "  - dx - rho*cos(theta)*dphi\n"
           "  - dy - rho*sin(theta)*dphi\n";
  }
  const RunResult r = analyze(spec, dir);
  expect_rejected(r, spec, spec + ":7:", {"error:"});
}

const char* kCoinHead =
    "system: coin\n"
    "parameters: {m: 2.0, J: 1.5, Ih: 0.2, rho: 1.0}\n"
    "coordinates:\n"
    "  s: [x, y, phi]\n"
    "  r: [theta]\n";
const char* kCoinConstraints =
    "constraints:\n"
    "  - dx - rho*cos(theta)*dphi\n"
    "  - dy - rho*sin(theta)*dphi\n";

std::string write_spec(const TempDir& dir, const std::string& name, const std::string& text) {
  const std::string spec = (dir.path() / name).string();
  std::ofstream(spec) << text;
  return spec;
}

// 10 000 terms sin(k*theta)*dtheta^2, k = 1 … 10000 (over 120 s before the limits): refused at
// the first multiple beyond the angle-multiple limit (k = 65).
TEST(bad_input_generated, TenThousandTrigTerms) {
  TempDir dir;
  std::string ke = "kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2";
  for (int k = 1; k <= 10000; ++k) ke += " + sin(" + std::to_string(k) + "*theta)*dtheta^2/100000";
  const std::string spec = write_spec(dir, "trig_terms.yaml", std::string(kCoinHead) + ke + "\n" + kCoinConstraints);
  const RunResult r = analyze(spec, dir);
  expect_rejected(r, spec, spec + ":6:", {"'sin' of the multiple 65 of an angle", "--limit angle-multiple=N"});
}

// 10 000 distinct terms sin(theta + k/10000)*dtheta^2: no multiple is too large, but the
// expression is beyond the expanded-terms limit.
TEST(bad_input_generated, TenThousandDistinctTerms) {
  TempDir dir;
  std::string ke = "kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2";
  for (int k = 1; k <= 10000; ++k) ke += " + sin(theta + " + std::to_string(k) + "/10000)*dtheta^2/100000";
  const std::string spec =
      write_spec(dir, "distinct_terms.yaml", std::string(kCoinHead) + ke + "\n" + kCoinConstraints);
  const RunResult r = analyze(spec, dir);
  expect_rejected(r, spec, spec + ":6:17: error:", {"terms once multiplied out", "--limit expanded-terms=N"});
}

// A 200 KB expression with an error at its end: the diagnostic quotes at most about 200
// characters of it (the middle elided), and still points at the offending column.
TEST(bad_input_generated, LongExpressionIsQuotedShortly) {
  TempDir dir;
  std::string ke = "kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2";
  for (int k = 0; k < 10000; ++k) ke += " + m*dx^2/10000";
  const std::size_t column = ke.size() + 4;  // after " + ": the undefined symbol
  ke += " + Ix*dtheta^2";
  const std::string spec = write_spec(dir, "long.yaml", std::string(kCoinHead) + ke + "\n" + kCoinConstraints);
  const RunResult r = analyze(spec, dir);
  expect_rejected(r, spec, spec + ":6:" + std::to_string(column) + ": error:", {"undefined symbol 'Ix'", "…"});
  EXPECT_LT(r.first_line.size(), 400u) << r.first_line;
}

// The spec is read once: from a pipe it is analysed and its hash is that of its content (it was
// the empty string's when the file was read a second time for the hash).
TEST(bad_input_file, SpecFromAPipeHasTheFilesHash) {
  TempDir dir;
  const std::string coin = kSourceDir + "/systems/vertical_coin.yaml";
  const RunResult from_file = analyze(coin, dir);
  ASSERT_EQ(from_file.exit_code, 0) << from_file.err;
  const std::string file_json = read_text(dir.path() / "out.json");
  const RunResult from_pipe = analyze("/dev/stdin", dir, "< " + shell_quote(coin));
  ASSERT_EQ(from_pipe.exit_code, 0) << from_pipe.err;
  const std::string pipe_json = read_text(dir.path() / "out.json");
  auto hash_of = [](const std::string& json) {
    const std::size_t at = json.find("\"hash\": \"");
    return at == std::string::npos ? std::string() : json.substr(at + 9, 64);
  };
  EXPECT_EQ(hash_of(pipe_json).size(), 64u) << pipe_json.substr(0, 400);
  EXPECT_EQ(hash_of(pipe_json), hash_of(file_json));
  EXPECT_NE(hash_of(pipe_json), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855")
      << "the empty string's SHA-256";
}

// A device that never ends is not read forever.
TEST(bad_input_file, EndlessDeviceIsRefused) {
  TempDir dir;
  const RunResult r = analyze("/dev/zero", dir);
  expect_rejected(r, "/dev/zero", "/dev/zero: error:", {"larger than 16 MiB", "--limit spec-size=N"});
}

// Definiteness is scale-free: Ih = 2e12 next to m = 2 is positive definite (it was reported "not
// positive definite: eigenvalue 1.5").
TEST(bad_input_positive_control, LargeScaleInertiaIsPositiveDefinite) {
  TempDir dir;
  const std::string spec = write_spec(dir, "scaled.yaml",
                                      "system: coin\nparameters: {m: 2.0, J: 1.5, Ih: 2e12, rho: 1.0}\n"
                                      "coordinates: {s: [x, y, phi], r: [theta]}\n"
                                      "kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2\n" +
                                          std::string(kCoinConstraints));
  const RunResult r = analyze(spec, dir);
  ASSERT_TRUE(r.exited) << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("positive definite"), std::string::npos) << r.err;
  EXPECT_TRUE(r.json_exists);
}

// A limit is raised on the command line: Ih^100 is refused by default and analysed with
// --limit exponent=100.
TEST(bad_input_positive_control, LimitCanBeRaised) {
  TempDir dir;
  const std::string spec = write_spec(dir, "power.yaml",
                                      "system: coin\nparameters: {m: 2.0, J: 1.5, Ih: 1.0, rho: 1.0}\n"
                                      "coordinates: {s: [x, y, phi], r: [theta]}\n"
                                      "kinetic_energy: m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih^100/2*dtheta^2\n" +
                                          std::string(kCoinConstraints));
  const RunResult refused = analyze(spec, dir);
  expect_rejected(refused, spec, spec + ":4:50: error:", {"exponent 100 is beyond the limit"});
  const RunResult raised = analyze(spec, dir, "--limit exponent=100");
  EXPECT_EQ(raised.exit_code, 0) << raised.err;
}

// The time budget: a 256-robot formation takes several seconds (6.3 s measured on 2026-12-23; a
// 64-robot one now finishes in 0.6 s, within the budget); with --time-budget 0.5 the watchdog
// stops pcdgen with exit 1, a located message naming the phase, and no output file.
TEST(bad_input_budget, TimeBudgetStopsTheRun) {
  TempDir dir;
  const std::string spec = write_spec(dir, "formation256.yaml", pcdgen::bench::formation_spec(256));
  const RunResult r = analyze(spec, dir, "--time-budget 0.5");
  expect_rejected(r, spec, spec + ": error: time budget of 0.5 s exceeded during ", {"(override with --time-budget)"});
}

// The memory bound: far too little address space for the coin is a located error, exit 1, no
// output (std::bad_alloc from anywhere, CLN's allocator included, is reported so).
TEST(bad_input_budget, MemoryLimitStopsTheRun) {
  if (!pcdgen::budget::memory_limit_supported()) GTEST_SKIP() << "no RLIMIT_AS under sanitizers";
  TempDir dir;
  const std::string spec = kSourceDir + "/systems/vertical_coin.yaml";
  const RunResult r = analyze(spec, dir, "--memory-limit 16M");
  expect_rejected(r, spec, spec + ": error: memory limit of 16 MiB exceeded during ",
                  {"(override with --memory-limit)"});
}

TEST(bad_input_positive_control, VerticalCoinWritesBothReports) {
  TempDir dir;
  const std::string spec = kSourceDir + "/systems/vertical_coin.yaml";
  const RunResult r = analyze(spec, dir);
  ASSERT_TRUE(r.exited) << "killed by signal " << r.signal << "\nstderr:\n" << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.json_exists);
  EXPECT_TRUE(r.markdown_exists);
  EXPECT_GT(r.json_size, 0u);
  EXPECT_GT(r.markdown_size, 0u);
}

}  // namespace
