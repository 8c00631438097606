#include "cli/number_checks.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace pcdgen::cli {

CLI::Validator number_check(const NumberRule& rule) {
  return CLI::Validator(
      [rule](std::string& text) {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size()) return "expected a number, got '" + text + "'";
        return satisfies(rule, v) ? std::string() : "expected " + rule_text(rule) + ", got '" + text + "'";
      },
      "NUMBER");
}

CLI::Validator simulator_option_check(std::string_view flag) {
  const auto rule = number_option_rule(flag);
  if (!rule) throw std::logic_error("no rule for the simulator option --" + std::string(flag));
  return number_check(*rule);
}

}  // namespace pcdgen::cli
