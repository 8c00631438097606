// libFuzzer target: the input bytes are a whole spec file (YAML), read and turned into a model.
// Seeds: systems/, the bad-input corpus and the analysis specs (tests/fuzz/run_fuzzer.sh).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pcdgen::fuzz::read_and_build(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
