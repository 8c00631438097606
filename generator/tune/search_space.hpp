#pragma once
// What `pcdgen tune` may change, and within which box (docs/tuning.md): the scalar gains the
// controller uses (ks, the PBVC profile's frequency and amplitude, ...), the diagonal gains bs, kp,
// kd as one multiplier each of the spec's entries, and for PBSC the strip half-width δm as a
// fraction of the manifolds' separation D. The default box is the spec's value ×/÷ a factor; a
// stated range replaces it. The optimiser sees the unit cube, each coordinate mapped onto its box
// logarithmically (positive boxes: gains act by ratios) or linearly.
//
// Joint tuning (two controllers, one search): bs, kp, kd are shared by construction (one
// control.gains entry each), and so is a scalar gain both controllers use without a per-controller
// override; each is one coordinate. A gain one controller alone uses, a gain with a per-controller
// override, and PBSC's δm are that controller's own coordinates, named CONTROLLER.NAME.
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "analysis/controller_plan.hpp"
#include "model/model.hpp"

namespace pcdgen {

// Settings of `tune` no candidate could satisfy, or that are not numbers: exit 1, nothing written.
class TuneSettingsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class CoordinateKind { scalar_gain, diagonal_gain, delta_m };

struct TuneCoordinate {
  std::string name;  // the spec's gain name, bs, kp, kd, or delta_m; in a joint search CONTROLLER.NAME for own ones
  std::string gain;  // the spec's gain name, bs, kp, kd, or delta_m (without the controller)
  // The controller whose gain it is ("": every tuned controller's: bs, kp, kd, and in a joint
  // search a scalar gain both use from control.gains).
  std::string owner;
  CoordinateKind kind = CoordinateKind::scalar_gain;
  // scalar_gain: the value; diagonal_gain: the multiplier of `entries`; delta_m: δm / D.
  double lower = 0, upper = 0, spec = 0;
  bool logarithmic = false;
  std::vector<double> entries;  // diagonal_gain: the spec's bs, kp or kd
  // scalar_gain: ϕs is homogeneous of degree 1 in it (ϕs(c·k) = c·ϕs(k), checked symbolically):
  // the stop level scales by value / spec. false: ϕs does not depend on it.
  bool scales_potential = false;
};

struct SearchOptions {
  std::vector<std::string> controllers = {"pbvc"};          // pbvc and/or pbsc (two: a joint search)
  std::vector<std::string> free;                            // empty: every gain the controllers use
  std::map<std::string, std::pair<double, double>> ranges;  // NAME → [lower, upper]
  double factor = 3;                                        // default box: spec ×/÷ factor
};

struct SearchSpace {
  std::vector<TuneCoordinate> coordinates;
  std::size_t size() const { return coordinates.size(); }
  // Unit cube → coordinate values, and back (clamped into the box).
  std::vector<double> values(const std::vector<double>& unit) const;
  std::vector<double> unit(const std::vector<double>& values) const;
  std::vector<double> spec_values() const;
  // The coordinates one controller sees (shared and its own), named by their gain, with their
  // values out of `all` (one value per coordinate of this space).
  std::pair<SearchSpace, std::vector<double>> for_controller(const std::string& controller,
                                                             const std::vector<double>& all) const;
};

// The gains of the spec's controllers `options.controllers` the model can tune, by the rules above. Throws
// TuneSettingsError for a name that is not a free gain, an empty or non-finite box, a factor ≤ 1,
// and SpecError (at the gain) for a gain of ϕs in which ϕs is not homogeneous of degree 1.
SearchSpace search_space(const Model& model, const ControllerPlan& plan, const SearchOptions& options);

// The spec's value of scalar gain `name` for `controller` (its per-controller override, else
// control.gains).
double spec_gain(const Model& model, const std::string& controller, const std::string& name);

}  // namespace pcdgen
