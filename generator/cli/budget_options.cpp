#include "cli/budget_options.hpp"

#include "cli/number_checks.hpp"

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
  // At most 2^40 MiB (1 EiB), so the limit in bytes fits RLIMIT_AS's 64 bits; a size below 1 MiB
  // is refused rather than rounded to 0, which would mean no limit at all.
  constexpr long long largest_mib = 1LL << 40;
  const std::string unit = text.substr(used);
  long long mib = -1;
  if (unit.empty() || unit == "M" || unit == "MiB")
    mib = value;
  else if (unit == "G" || unit == "GiB")
    mib = value > largest_mib / 1024 ? -1 : value * 1024;
  else if (unit == "K" || unit == "KiB")
    mib = value > 0 && value < 1024 ? -1 : value / 1024;
  return mib > largest_mib ? -1 : mib;
}

void add_budget_options(CLI::App* cmd, const std::string* spec, const char* phase) {
  auto options = std::make_shared<BudgetOptions>();
  cmd->add_option("--time-budget", options->seconds,
                  "seconds the whole command may take (default 600, 0: no limit); past it pcdgen stops with "
                  "exit 1, writing nothing")
      ->check(number_check({0, false, 1e7}));
  cmd->add_option("--memory-limit", options->memory,
                  "address-space limit, e.g. 8G (default), 512M, 0 for none; beyond it pcdgen stops with exit 1")
      ->check([](const std::string& v) {
        return parse_memory_size(v) < 0
                   ? std::string("expected a size from 1M to 1073741824G such as 8G or 512M, or 0 for none")
                   : std::string();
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
