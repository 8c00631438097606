#pragma once
// The options every command shares for its resource budget (docs/cli.md, "Budgets and limits"):
// --time-budget SECONDS, --memory-limit SIZE and --limit NAME=VALUE (the spec limits of
// docs/spec-format.md). They take effect as soon as the command line is parsed.
#include <CLI/CLI.hpp>
#include <string>

namespace pcdgen::cli {

// `spec` is the command's spec-path variable (named in the messages); `phase` names the work
// for a budget that runs out outside any finer phase (e.g. "simulation").
void add_budget_options(CLI::App* cmd, const std::string* spec, const char* phase);

// "8G", "512M", "1024K" (binary units), a plain number of MiB, or 0 for none; -1 if malformed.
long long parse_memory_size(const std::string& text);

}  // namespace pcdgen::cli
