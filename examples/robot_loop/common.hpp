#pragma once
// What both programs share: the robot's generated model, the controller names, strict option
// parsing and JSON numbers.
//
// The model comes from CMake (ROBOT_LOOP_HEADER, ROBOT_LOOP_MODEL): the programs are written
// against pcdgen's Model interface, not one robot, so another spec needs no change here.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include ROBOT_LOOP_HEADER

namespace robot_loop {

using Model = ROBOT_LOOP_MODEL;

inline bool parse_controller(const char* name, pcdgen::Controller& c) {
  if (std::strcmp(name, "pbvc") == 0) return c = pcdgen::Controller::pbvc, true;
  if (std::strcmp(name, "pbsc") == 0) return c = pcdgen::Controller::pbsc, true;
  return false;
}
inline const char* controller_name(pcdgen::Controller c) { return c == pcdgen::Controller::pbsc ? "pbsc" : "pbvc"; }

// A whole argument as a finite number in [lo, hi]; a trailing character, "nan" or an overflow is
// refused rather than read as something else.
inline bool parse_number(const char* text, double lo, double hi, double& out) {
  if (!text || !*text) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) return false;
  out = v;
  return true;
}

// Command-line options as "--name value" pairs; `usage` is printed on any mistake.
struct Options {
  int argc;
  char** argv;
  const char* usage;
  int i = 1;

  [[noreturn]] void fail(const std::string& why) const {
    std::fprintf(stderr, "%s: %s\n%s", argv[0], why.c_str(), usage);
    std::exit(2);
  }
  bool more() const { return i < argc; }
  bool is(const char* name) const { return std::strcmp(argv[i], name) == 0; }
  const char* value() {
    if (i + 1 >= argc) fail(std::string(argv[i]) + " needs a value");
    ++i;
    return argv[i];
  }
  double number(double lo, double hi) {
    const char* name = argv[i];
    const char* text = value();
    double v;
    if (!parse_number(text, lo, hi, v))
      fail(std::string(name) + ": '" + text + "' is not a number in [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "]");
    return v;
  }
};

// A JSON number, or null for what JSON cannot hold (a NaN from a solve that did not converge).
inline std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", x);
  return text;
}

}  // namespace robot_loop
