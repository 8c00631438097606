#pragma once
// Spec -> Model: parses every expression, derives M from the kinetic energy (or takes it as
// given), splits the Pfaffian rows into their action on s, stacks agents, and enforces the
// structure of the paper's Sec. II. Each violation is a SpecError at the spec location it is
// about; all of them are collected and thrown together (SpecErrors, spec/diagnostic.hpp) so a
// user fixes a file in one pass.
#include "model/model.hpp"
#include "spec/diagnostic.hpp"
#include "spec/spec.hpp"

namespace pcdgen {

Model build_model(const Spec& spec);

}  // namespace pcdgen
