#include "fuzz_contract.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>

#include "model/build_model.hpp"
#include "spec/diagnostic.hpp"
#include "spec/spec_reader.hpp"

namespace pcdgen::fuzz {

namespace {

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "pcdgen fuzz finding: %s\n", what.c_str());
  std::abort();
}

void check_located(const SpecError& e) {
  if (e.where().file != kSpecName) finding("error names the file '" + e.where().file + "': " + e.what());
  if (e.where().line < 1) finding(std::string("error without a line: ") + e.what());
  if (e.message().empty()) finding(std::string("error without a message: ") + e.what());
}

}  // namespace

void read_and_build(const std::string& text) {
  try {
    const Spec spec = read_spec_text(text, kSpecName);
    build_model(spec);
  } catch (const SpecErrors& e) {
    if (e.errors().empty()) finding("SpecErrors with no error");
    for (const SpecError& error : e.errors()) check_located(error);
  } catch (const SpecError& e) {
    check_located(e);
  } catch (const std::exception& e) {
    finding(std::string("undocumented exception: ") + e.what());
  }
}

}  // namespace pcdgen::fuzz
