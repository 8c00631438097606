// The canonical form modulo sin² + cos² = 1 and the angle-addition identities
// (symbolic/trig_canonical.hpp), and simplify()'s use of it for printing.
#include <gtest/gtest.h>

#include "symbolic/canonical_order.hpp"
#include "symbolic/simplify.hpp"
#include "symbolic/trig_canonical.hpp"

namespace pcdgen {
namespace trig_canonical_test {

using GiNaC::cos;
using GiNaC::ex;
using GiNaC::pow;
using GiNaC::sin;

const GiNaC::symbol a("a"), b("b"), l("l"), m("m"), psi("psi"), theta("theta");

ex form(const ex& e) {
  const auto f = trig_canonical(e);
  EXPECT_TRUE(f.has_value()) << canonical_text(e);
  return f ? *f : ex(GiNaC::symbol("no_form"));
}

// Two forms are the same when their canonical texts are (the printed result is what matters).
void expect_same_form(const ex& x, const ex& y) {
  EXPECT_EQ(canonical_text(form(x)), canonical_text(form(y))) << canonical_text(x) << " vs " << canonical_text(y);
}

TEST(TrigCanonical, AngleAdditionCancelsToZero) {
  EXPECT_TRUE(form(sin(a + b) - (sin(a) * cos(b) + cos(a) * sin(b))).is_zero());
  EXPECT_TRUE(form(cos(a - b) - (cos(a) * cos(b) + sin(a) * sin(b))).is_zero());
  // Not an identity: the form must stay nonzero (sin(a + b) is not sin a cos b − cos a sin b).
  EXPECT_FALSE(form(sin(a + b) - (sin(a) * cos(b) - cos(a) * sin(b))).is_zero());
}

TEST(TrigCanonical, PythagoreanIdentityIsOne) {
  EXPECT_EQ(form(pow(sin(a), 2) + pow(cos(a), 2)), ex(1));
  EXPECT_EQ(form(pow(sin(a + b), 2) + pow(cos(a + b), 2)), ex(1));
  EXPECT_EQ(canonical_text(form(m * (pow(sin(a), 4) + 2 * pow(sin(a), 2) * pow(cos(a), 2) + pow(cos(a), 4)))), "m");
}

TEST(TrigCanonical, DoubleAngleFormsAgree) {
  const ex c2 = cos(2 * a);
  expect_same_form(c2, 2 * pow(cos(a), 2) - 1);
  expect_same_form(c2, 1 - 2 * pow(sin(a), 2));
  expect_same_form(c2, pow(cos(a), 2) - pow(sin(a), 2));
  expect_same_form(sin(2 * a - 2 * b), 2 * sin(a - b) * cos(a - b));
  // cos 2a is not 2 cos² a: the forms must differ.
  EXPECT_NE(canonical_text(form(c2)), canonical_text(form(2 * pow(cos(a), 2))));
}

TEST(TrigCanonical, NegativeArguments) {
  expect_same_form(sin(-a), -sin(a));
  expect_same_form(cos(-a), cos(a));
  expect_same_form(cos(a - b), cos(b - a));
  expect_same_form(sin(a - b), -sin(b - a));
  expect_same_form(sin(-3 * a), -3 * sin(a) + 4 * pow(sin(a), 3));
  // The expansion has only sin/cos of the atoms a and b left.
  EXPECT_FALSE(has_compound_trig(form(sin(2 * a - b) * cos(-b))));
}

TEST(TrigCanonical, FractionsWithSinesInTheDenominator) {
  // sin a / (1 − cos a) = (1 + cos a) / sin a: a common form, although neither is written so.
  expect_same_form(sin(a) / (1 - cos(a)), (1 + cos(a)) / sin(a));
  expect_same_form((1 - pow(cos(a), 2)) / sin(a), sin(a));
  EXPECT_FALSE(form(sin(a) / (1 - cos(a)) - (1 - cos(a)) / sin(a)).is_zero());
}

TEST(TrigCanonical, IsIdempotent) {
  for (const ex& e : {sin(a + b) * cos(a - b), cos(2 * a) / (1 + sin(b)), m * l * sin(psi + theta) - cos(theta),
                      pow(sin(a - b), 3) + a * cos(3 * b)}) {
    const ex once = form(e);
    EXPECT_EQ(canonical_text(form(once)), canonical_text(once)) << canonical_text(e);
    EXPECT_TRUE(is_zero_exactly(once - e)) << canonical_text(e);
  }
}

TEST(TrigCanonical, DependenceModuloIdentities) {
  EXPECT_FALSE(may_depend_on(a * (pow(cos(theta), 2) + pow(sin(theta), 2)), theta));
  const ex disguised = (cos(psi + theta) * sin(theta) - cos(theta) * sin(psi + theta)) * l * m;
  EXPECT_FALSE(may_depend_on(disguised, theta));
  EXPECT_TRUE(may_depend_on(disguised, psi));
  EXPECT_TRUE(may_depend_on(cos(theta), theta));
  EXPECT_TRUE(may_depend_on(sin(psi + theta) - sin(psi), theta));
  EXPECT_FALSE(may_depend_on(cos(psi), theta));
}

// The printed form (simplify) of an entry that is −l·m·sin ψ in disguise is −l·m·sin ψ, and of a
// constant in disguise that constant; an entry without identities keeps its shorter form.
TEST(TrigCanonical, SimplifyPrintsTheFormWithoutTheHiddenCoordinate) {
  const ex disguised = (cos(psi + theta) * sin(theta) - cos(theta) * sin(psi + theta)) * l * m;
  EXPECT_EQ(canonical_text(simplify(disguised)), canonical_text(-l * m * sin(psi)));
  EXPECT_EQ(canonical_text(simplify(m * (pow(cos(psi + theta), 2) + pow(sin(psi + theta), 2)))), "m");
  EXPECT_EQ(canonical_text(simplify(cos(psi + theta))), canonical_text(cos(psi + theta)));
  EXPECT_EQ(canonical_text(simplify(sin(2 * theta - 2 * psi) - 2 * sin(theta - psi) * cos(theta - psi))), "0");
}

}  // namespace trig_canonical_test
}  // namespace pcdgen
