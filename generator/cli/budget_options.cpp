#include "cli/budget_options.hpp"

#include <memory>

#include "io/budget.hpp"
#include "spec/diagnostic.hpp"
#include "spec/limits.hpp"

namespace pcdgen::cli {
namespace {

struct BudgetOptions {
  double seconds = 600;
  std::string memory = "8G";
  std::vector<std::string> limits;
};

}  // namespace

long long parse_memory_size(const std::string& text) {
  if (text.empty()) return -1;
  std::size_t used = 0;
  long long value = 0;
  try {
    value = std::stoll(text, &used);
  } catch (const std::exception&) {
    return -1;
  }
  if (value < 0) return -1;
  const std::string unit = text.substr(used);
  if (unit.empty() || unit == "M" || unit == "MiB") return value;
  if (unit == "G" || unit == "GiB") return value > (1LL << 40) ? -1 : value * 1024;
  if (unit == "K" || unit == "KiB") return value / 1024;
  return -1;
}

void add_budget_options(CLI::App* cmd, const std::string* spec, const char* phase) {
  auto options = std::make_shared<BudgetOptions>();
  cmd->add_option("--time-budget", options->seconds,
                  "seconds the whole command may take (default 600, 0: no limit); past it pcdgen stops with "
                  "exit 1, writing nothing")
      ->check(CLI::Range(0.0, 1e7));
  cmd->add_option("--memory-limit", options->memory,
                  "address-space limit, e.g. 8G (default), 512M, 0 for none; beyond it pcdgen stops with exit 1")
      ->check([](const std::string& v) {
        return parse_memory_size(v) < 0 ? std::string("expected a size such as 8G, 512M or 0") : std::string();
      });
  cmd->add_option("--limit", options->limits,
                  "raise (or lower) a spec limit, NAME=VALUE: exponent, number-exponent, number-digits, "
                  "angle-multiple, expanded-terms, nesting, agents, coordinates (docs/spec-format.md, Limits)")
      ->check([](const std::string& v) {
        try {
          const SpecLimits saved = spec_limits();
          set_limit(v);
          spec_limits() = saved;
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      });
  cmd->parse_complete_callback([options, spec, phase] {
    for (const auto& l : options->limits) set_limit(l);
    static std::unique_ptr<budget::Phase> command_phase;
    command_phase = std::make_unique<budget::Phase>(phase);
    budget::start(SourceLocation{*spec, 0, 0}.str(), options->seconds,
                  static_cast<unsigned long>(parse_memory_size(options->memory)));
  });
}

}  // namespace pcdgen::cli
