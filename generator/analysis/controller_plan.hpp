#pragma once
// Everything the controllers of Sec. IV are generated from, decided once and then only read: the
// symbolic terms (analysis/control_terms.hpp), Theorem 3's switching thresholds
// (analysis/switching_thresholds.hpp) and Sec. IV-D's uncertainty structure
// (analysis/parameter_uncertainty.hpp). The emitter, `tune`, the reports and the CLI take a plan
// (or the part they need) and cannot change it, so what the generated header says about the
// thresholds and the uncertainty is what was derived for exactly these terms.
//
// The separation D of the switching manifolds is the one input that is not symbolic: the spec's
// pbsc.separation, or else a number found by optimisation (design/, a later stage, which the
// caller hands in as a SeparationSource so that analysis/ does not depend on it).
#include <functional>
#include <string>
#include <utility>

#include "analysis/control_terms.hpp"
#include "analysis/decomposition.hpp"
#include "analysis/parameter_uncertainty.hpp"
#include "analysis/switching_thresholds.hpp"
#include "model/model.hpp"

namespace pcdgen {

// D as a SeparationSource found it: `source` says how (it goes into the generated header), and
// `reason` why not when it was not found.
struct SeparationEstimate {
  bool found = false;
  double D = 0;
  std::string source, reason;
};

// Asked for D only when the spec has two or more switching configurations, a ϕs and no
// pbsc.separation of its own.
using SeparationSource = std::function<SeparationEstimate(const Model&, const Decomposition&, const ControlTerms&)>;

// A source that finds none: for callers with no optimiser at hand (tests, determinism checks),
// whose plan then has no thresholds and says so.
SeparationEstimate no_separation(const Model&, const Decomposition&, const ControlTerms&);

class ControllerPlan {
 public:
  const ControlTerms& terms() const { return terms_; }
  // Always a derivation: `available` false with the reason when the spec has no switching set of
  // two or more configurations, no ϕs, or no separation D.
  const ThresholdDerivation& thresholds() const { return thresholds_; }
  const UncertaintyStructure& uncertainty() const { return uncertainty_; }
  // What the generated PBSC uses: the derived thresholds where they are available, else the
  // spec's values (or the defaults) with no separation, no D and no threshold εv* (0: unknown),
  // which the simulation summary flags.
  SwitchingThresholds generated_thresholds() const;

 private:
  ControllerPlan(ControlTerms terms, ThresholdDerivation thresholds, UncertaintyStructure uncertainty)
      : terms_(std::move(terms)), thresholds_(std::move(thresholds)), uncertainty_(std::move(uncertainty)) {}
  friend ControllerPlan plan_controllers(const Model& model, const Decomposition& d, ControlTerms terms,
                                         const SeparationSource& separation);

  ControlTerms terms_;
  ThresholdDerivation thresholds_;
  UncertaintyStructure uncertainty_;
};

// The uncertainty structure for these terms, then the thresholds from the spec's D or the
// source's (asked at most once).
ControllerPlan plan_controllers(const Model& model, const Decomposition& d, ControlTerms terms,
                                const SeparationSource& separation);

}  // namespace pcdgen
