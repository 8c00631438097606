#pragma once
// The command line's checks of number options, from the runtime's rules (pcdgen/settings.hpp), so
// that pcdgen, the generated simulator and Python's simulate() accept the same values. CLI11's own
// range checks let NaN through (every comparison with NaN is false); these do not.
#include <CLI/CLI.hpp>
#include <string_view>

#include "pcdgen/settings.hpp"

namespace pcdgen::cli {

// A check that the text is a number satisfying `rule`.
CLI::Validator number_check(const NumberRule& rule);

// The check of the simulator's option `flag` (without "--"), by its rule in settings.hpp. A flag
// with no rule there is a programming error (std::logic_error when the command line is built).
CLI::Validator simulator_option_check(std::string_view flag);

}  // namespace pcdgen::cli
