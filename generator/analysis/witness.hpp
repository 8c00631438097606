#pragma once
// Exact evaluation at rational points, shared by the rank certificate (analysis/rank_certificate)
// and the witnesses that refute a claim. Angles are placed on rational points of the unit circle,
// cos θ = (1 − u²)/(1 + u²), sin θ = 2u/(1 + u²), so trigonometric fields stay rational; parameters
// take their exact values (the decimals the spec wrote); other symbols rational values (shape coordinates
// inside their bounds).
#include <ginac/ginac.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "model/model.hpp"

#include "symbolic/canonical_order.hpp"

namespace pcdgen {

// The symbols of an expression (after expand_trig), as the point construction needs them.
struct PointSymbols {
  // In canonical (name) order: the point's values are handed out in this order, and described.
  std::set<GiNaC::ex, CanonicalLess> angles;  // symbols that are the argument of sin or cos
  std::set<GiNaC::ex, CanonicalLess> plain;   // symbols elsewhere (inside compound sin/cos arguments too)
  bool compound = false;                      // some sin or cos has a compound argument
  void collect(const GiNaC::ex& expanded);
};

// The rational a double stands for in the spec: its shortest round-trip decimal, exactly (0.3 is
// 3/10, not 5404319552844595/18014398509481984), so 2·0.3 = 3·0.2 holds as the spec means it.
GiNaC::numeric exact_decimal(double v);

// Parameters with numeric defaults, at their exact values (exact_decimal): a witness refutes a
// claim about the spec's robot, not about a neighbour.
GiNaC::exmap rational_parameters(const Model& model);

// The parameters a claim may be decided at: every system parameter but the `uncertain` ones,
// whose controllers (Sec. IV-D) need the claim for every value in their bounds. Exact values.
GiNaC::exmap fixed_parameter_values(const Model& model);

struct RationalPoint {
  GiNaC::exmap trig;   // sin(a), cos(a) -> rationals on the unit circle
  GiNaC::exmap plain;  // plain symbols -> rationals; an angle also used outside sin/cos -> 2 atan(u), exactly
  std::string described;
};

constexpr int kRationalPointAttempts = 6;

// The attempt-th point (0 <= attempt < kRationalPointAttempts), different per angle and attempt.
// Apply `trig` before `plain` (then the parameters): sin(a) must be replaced before a is.
// `full_description`: every value, parameters included (a witness is quoted in full); otherwise the
// description stops near 200 characters and leaves out the parameters (the rank certificate).
RationalPoint rational_point(const Model& model, const PointSymbols& symbols, const GiNaC::exmap& parameters,
                             int attempt, bool full_description);

// x with `digits` significant decimal digits, e.g. "-1.2345…e-3" (exact rounding of x's value).
std::string decimal_text(const GiNaC::numeric& x, int digits = 50);

// A point where a residual is provably nonzero: the evidence that refutes a claim.
struct Witness {
  std::string entry;   // e.g. "Hs - Hsᵀ[1,2]"
  std::string point;   // e.g. "theta: (cos, sin) = (3/5, 4/5); m = 1"
  std::string value;   // the exact rational, or 50 significant digits
  bool exact = false;  // exact rational arithmetic; otherwise CLN at 50 and 100 digits agreeing far below |value|
  std::vector<GiNaC::exmap> substitution;  // the point, to apply in order (sin/cos, symbols, parameters)
};

// Looks for a witness at the rational points: exact rational evaluation where the residual is
// rational there; otherwise (square roots, an angle used outside sin/cos) CLN evaluation at 50 and
// at 100 digits, accepted only when |value| > 1e-20 and the two agree to 1e-30 relative to |value|, a
// margin twenty orders of magnitude above the 50-digit rounding error of well-scaled entries.
std::optional<Witness> find_witness(const Model& model, const GiNaC::ex& residual, const std::string& entry);

// The largest |residual| over the points, evaluated with CLN at 60 digits after converting every
// value (including double-valued parameters) to the exact rational it is; nullopt if some point
// does not give a real number.
std::optional<GiNaC::numeric> largest_residual(const GiNaC::ex& residual, const std::vector<GiNaC::exmap>& points);

}  // namespace pcdgen
