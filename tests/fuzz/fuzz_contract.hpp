#pragma once
// What the fuzz targets assert about one input: reading it as a spec and building its model either
// succeeds or throws the project's documented errors (SpecError, SpecErrors), each located in the
// spec by a line (so a user can find the problem). Anything else escaping is a finding: the
// target prints it and aborts, which libFuzzer records as a crash and the replay test as a failure.
#include <string>

namespace pcdgen::fuzz {

// The file name the targets give the spec text; every error must name it.
inline constexpr const char* kSpecName = "fuzz.yaml";

// Runs read_spec_text(text, kSpecName) and build_model(), checking the contract above.
void read_and_build(const std::string& text);

}  // namespace pcdgen::fuzz
