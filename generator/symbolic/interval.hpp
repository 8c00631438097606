#pragma once
// Outward-rounded interval arithmetic over GiNaC expressions: an enclosure of every value an
// expression takes when its symbols range over a box. It is what turns a claim "for every r in
// the bounds" into a proof (analysis/definiteness: pivots bounded away from zero; the certified
// c̄, λ̄ of Theorem 3's thresholds), so every operation must contain the true result:
//
// - +, −, × and / are IEEE double operations, correctly rounded (error ≤ ½ ulp), widened by one
//   ulp each way (std::nextafter); sqrt too. sin, cos, tan, exp, log come from libm, which is
//   accurate to about 1 ulp but not guaranteed correctly rounded, so they are widened by 4 ulps.
//   Rationals are converted by CLN and widened by 2 ulps unless they are small integers.
// - x^k for integer k: monotone pieces evaluated at the endpoints (even powers are ≥ 0); 1/x only
//   for x not containing 0. sin/cos are tight: the endpoint values, and ±1 wherever an extremum
//   kπ (cos) or (k + ½)π (sin) may lie inside, with π itself enclosed in two doubles.
// - Whatever is not defined on the whole box (a division by an interval containing 0, sqrt or log
//   of a possibly negative number, tan across a pole) has no enclosure: evaluation returns
//   nullopt, never an interval that would hide the pole. Infinite bounds are allowed (0 × ∞ is 0
//   here: the finite factor is exactly 0).
//
// The operands of sums and products are combined in canonical order (symbolic/canonical_order),
// so the last bits of a bound, and every decision made from them, are the same in every run.
#include <ginac/ginac.h>

#include <map>
#include <optional>
#include <vector>

namespace pcdgen {

class CanonicalOrder;

struct Interval {
  double lo, hi;
  bool contains_zero() const { return lo <= 0 && hi >= 0; }
  double width() const { return hi - lo; }
};

Interval interval_add(Interval a, Interval b);
Interval interval_sub(Interval a, Interval b);
Interval interval_mul(Interval a, Interval b);
std::optional<Interval> interval_div(Interval a, Interval b);  // nullopt when b contains 0
Interval interval_sqr(Interval a);
Interval interval_pow(Interval a, long k);  // k ≥ 0
Interval interval_sin(Interval a);
Interval interval_cos(Interval a);
Interval interval_point(double v);  // [v, v]
// Encloses π: the doubles either side of it.
Interval interval_pi();

using IntervalBox = std::map<GiNaC::ex, Interval, GiNaC::ex_is_less>;

// An expression compiled once for evaluation over many boxes. `variables` are the symbols whose
// intervals a box gives, by position; `constants` the other symbols (the parameters) with fixed
// enclosures. Throws std::invalid_argument for what it cannot enclose: another symbol, a float,
// a function other than sin, cos, tan, exp, log, a symbolic exponent, a constant other than π.
class IntervalExpression {
 public:
  IntervalExpression(const GiNaC::ex& e, const std::vector<GiNaC::ex>& variables, const IntervalBox& constants = {});
  // nullopt: the expression is not defined (or not bounded) somewhere in the box.
  std::optional<Interval> operator()(const std::vector<Interval>& box) const;

 private:
  enum class Op { constant, variable, add, mul, power, rational_power, sin, cos, tan, exp, log };
  struct Node {
    Op op = Op::constant;
    Interval value{0, 0};           // constant
    unsigned index = 0;             // variable
    long k = 0;                     // power: the integer exponent
    long p = 0, q = 1;              // rational_power: exponent p/q
    unsigned first = 0, count = 0;  // operands: args_[first, first + count)
  };
  unsigned compile(const GiNaC::ex& e, const std::map<GiNaC::ex, unsigned, GiNaC::ex_is_less>& variables,
                   const IntervalBox& constants, CanonicalOrder& order,
                   std::map<GiNaC::ex, unsigned, GiNaC::ex_is_less>& seen);
  std::vector<Node> nodes_;  // operands before the nodes that use them: evaluated in order
  std::vector<unsigned> args_;
};

// e over the box (every symbol of e must be a key of it); throws std::invalid_argument when e
// cannot be enclosed or is not defined on the whole box.
Interval interval_of(const GiNaC::ex& e, const IntervalBox& box);

// True when e is 2π-periodic in x: x occurs only in arguments k·x + c of sin, cos (k an integer, c
// free of x). Then e takes over [−π, π] every value it takes anywhere, so an angle the spec leaves
// unbounded may be enclosed over [−π, π].
bool periodic_in(const GiNaC::ex& e, const GiNaC::ex& x);

}  // namespace pcdgen
