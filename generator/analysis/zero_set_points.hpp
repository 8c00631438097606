#pragma once
// The numeric side of analysis/zero_set.hpp: points on a component (Gauss–Newton with
// minimal-norm steps, real roots of eliminants), the rank of the spanning vectors there and beside
// it, smoothness, and the text of points. Evidence for the report, never a proof.
#include <ginac/ginac.h>

#include <optional>
#include <string>
#include <vector>

#include "analysis/zero_set_problem.hpp"

namespace pcdgen::zero_set_detail {

using Point = std::vector<double>;  // values of the ring variables, in Prepared::variables order

double evaluate_at(const GiNaC::ex& e, const Prepared& p, const Point& z);
std::optional<Point> newton_onto(const Prepared& p, const std::vector<GiNaC::ex>& equations, Point z);
bool inside_bounds(const Prepared& p, const Point& z);
// A coordinate that is both x and (S, C) in the ring (RingVariable::mixed): x set to the 2π-shift
// of the angle of (S, C) nearest to it, so that z is a configuration, not a point of the relaxation.
void align_mixed(const Prepared& p, Point& z);
std::string number_text(double v);  // 0, pi/2, -3*pi/4, or 6 significant digits
std::string point_text(const Prepared& p, const Point& z);
std::vector<Point> starts(const Prepared& p, int count);  // deterministic, inside the bounds
// Rank drop at z and full rank at a nearby point off the component, with the evidence as text.
std::string confirm(const Prepared& p, const std::vector<GiNaC::ex>& generators, const Point& z, bool& confirmed);
std::vector<double> real_roots(const GiNaC::ex& poly, const GiNaC::symbol& x);
bool smooth_point(const Prepared& p, const std::vector<GiNaC::ex>& generators, const Point& z, int dimension);

}  // namespace pcdgen::zero_set_detail
