// The canonical order: text and operand order that do not depend on GiNaC's hash values (symbol
// serial numbers, type-information addresses), so equal expressions print equally in any run.
#include "symbolic/canonical_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "emit/cpp_printer.hpp"
#include "emit/cse.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;
using GiNaC::symbol;

// Symbols created in a given order get increasing serial numbers, and GiNaC orders sums and
// products by hashes of those: building the same expression from symbols created in the opposite
// order changes GiNaC's internal operand order (checked below), not the canonical text.
struct Symbols {
  symbol m, d, I, theta;
};

Symbols created_forwards() {
  symbol m("m"), d("d"), I("Ih"), theta("theta");
  return {m, d, I, theta};
}

Symbols created_backwards() {
  symbol theta("theta"), I("Ih"), d("d"), m("m");
  return {m, d, I, theta};
}

ex sample(const Symbols& s) {
  return s.m * pow(s.d, 2) + s.I - 3 * s.m * s.d * GiNaC::sin(s.theta) / (s.I + s.m) +
         GiNaC::numeric(2, 3) * GiNaC::cos(s.theta - s.d) - 5;
}

std::string ginac_dflt(const ex& e) {  // GiNaC's own text, in its hash order
  std::ostringstream os;
  os << GiNaC::dflt << e;
  return os.str();
}

TEST(CanonicalOrder, SameSumFromSymbolsCreatedInEitherOrderPrintsTheSame) {
  const Symbols a = created_forwards(), b = created_backwards();
  EXPECT_EQ(canonical_text(a.m * pow(a.d, 2) + a.I), "Ih+d^2*m");
  EXPECT_EQ(canonical_text(b.m * pow(b.d, 2) + b.I), "Ih+d^2*m");
  EXPECT_EQ(canonical_text(sample(a)), canonical_text(sample(b)));
  EXPECT_EQ(canonical_text(sample(a), TextStyle::python), canonical_text(sample(b), TextStyle::python));
}

TEST(CanonicalOrder, GinacItselfOrdersByCreationSoTheTestAboveMeansSomething) {
  // Over a few pairs of symbol sets, GiNaC's own text differs at least once: its order follows
  // serial numbers. (If it never did, the test above could not catch a printer that follows it.)
  bool differs = false;
  for (int k = 0; k < 8 && !differs; ++k)
    differs = ginac_dflt(sample(created_forwards())) != ginac_dflt(sample(created_backwards()));
  EXPECT_TRUE(differs);
}

TEST(CanonicalOrder, TextIsGinacNotationAndParsesBackToTheSameExpression) {
  const Symbols s = created_forwards();
  GiNaC::symtab table{{"m", s.m}, {"d", s.d}, {"Ih", s.I}, {"theta", s.theta}};
  GiNaC::parser reader(table, true);
  const std::vector<ex> cases = {
      sample(s),
      s.m / s.d,
      -s.m * s.d,
      pow(s.m + s.d, -2) * s.I,
      GiNaC::sqrt(s.m + s.I) - GiNaC::sqrt(s.d),
      pow(s.d, GiNaC::numeric(3, 2)) - GiNaC::numeric(-1, 7) * s.m,
      GiNaC::numeric(-2, 5) * pow(s.theta, 3) + 1,
      GiNaC::exp(-s.d * s.m) * GiNaC::log(s.I),
      pow(GiNaC::sin(s.theta), 2) + pow(GiNaC::cos(s.theta), 2) * s.m - s.d,
      (s.m - s.d) * (s.I + 2 * s.theta) * pow(s.m + s.I, -1),
  };
  for (const ex& e : cases) {
    // The same value (the structure may differ: signs of sum factors are canonical, not GiNaC's).
    const std::string math = canonical_text(e);
    EXPECT_TRUE(GiNaC::normal(reader(math) - e).is_zero()) << math << " vs " << e;
    std::string python = canonical_text(e, TextStyle::python);
    EXPECT_EQ(python.find('^'), std::string::npos) << python;
    for (std::size_t at; (at = python.find("**")) != std::string::npos;) python.replace(at, 2, "^");
    EXPECT_TRUE(GiNaC::normal(reader(python) - e).is_zero()) << python << " vs " << e;
  }
}

TEST(CanonicalOrder, CoefficientsDoNotDecideTheOrderOfTerms) {
  const Symbols s = created_backwards();
  // Terms order by what multiplies the coefficient; the constant goes last.
  EXPECT_EQ(canonical_text(7 * s.m - 2 * s.d + 3), "-2*d+7*m+3");
  EXPECT_EQ(canonical_text(-s.m + s.d - 1), "d-m-1");
  EXPECT_EQ(canonical_text(-2 * s.m * s.d), "-2*d*m");
  EXPECT_EQ(canonical_text(s.m * pow(s.d, -1)), "d^(-1)*m");
  EXPECT_EQ(canonical_text(GiNaC::sqrt(s.m) * s.d), "d*sqrt(m)");
}

TEST(CanonicalOrder, SumFactorsGetACanonicalSign) {
  // GiNaC re-signs a sum raised to an integer power by its hash-first term: (m-d)^2 may be kept
  // as (d-m)^2, x/(m-d) as -x/(d-m). The canonical text is the same either way.
  const Symbols s = created_forwards();
  EXPECT_EQ(canonical_text(pow(s.m - s.d, 2), TextStyle::python), "(d-m)**2");
  EXPECT_EQ(canonical_text(pow(s.d - s.m, 2), TextStyle::python), "(d-m)**2");
  EXPECT_EQ(canonical_text(s.I / (s.m - s.d)), canonical_text(-s.I / (s.d - s.m)));
  EXPECT_EQ(canonical_text(s.I / (s.m - s.d)), "-Ih*(d-m)^(-1)");
  EXPECT_EQ(canonical_text(s.I * (s.m - s.d)), "-Ih*(d-m)");
  EXPECT_EQ(canonical_text(pow(s.m - s.d, 3)), "-(d-m)^3");
  EXPECT_EQ(canonical_text(s.I + pow(s.m - s.d, 3)), "Ih-(d-m)^3");
  // More negative than positive terms: the sign comes out; the top-level sum keeps its own.
  EXPECT_EQ(canonical_text(s.I * (-s.m - s.d + s.theta)), "-Ih*(d+m-theta)");
  EXPECT_EQ(canonical_text(-s.m - s.d + s.theta), "-d-m+theta");
}

TEST(CanonicalOrder, OperandsPutTheCoefficientFirstInProductsAndTheConstantLastInSums) {
  const Symbols s = created_forwards();
  const std::vector<ex> factors = canonical_operands(-3 * s.theta * s.m * s.d);
  ASSERT_EQ(factors.size(), 4u);
  EXPECT_TRUE(factors[0].is_equal(-3));
  EXPECT_TRUE(factors[1].is_equal(s.d));
  EXPECT_TRUE(factors[3].is_equal(s.theta));
  const std::vector<ex> terms = canonical_operands(4 + s.theta + s.m * s.d);
  ASSERT_EQ(terms.size(), 3u);
  EXPECT_TRUE(terms[0].is_equal(s.d * s.m));
  EXPECT_TRUE(terms[2].is_equal(4));
}

TEST(CanonicalOrder, EmittedCppAndTemporariesDoNotDependOnSymbolCreationOrder) {
  auto emitted = [](const Symbols& s) {
    const CppNames names{{s.m, "p.m"}, {s.d, "p.d"}, {s.I, "p.I"}, {s.theta, "q[0]"}};
    const std::vector<ex> outputs = {sample(s), sample(s) * GiNaC::cos(s.theta) + GiNaC::sin(s.theta + s.d),
                                     pow(s.m * s.d + s.I, 2) - (s.m * s.d + s.I) * s.theta};
    const CseResult cse = eliminate_common_subexpressions(outputs, "t");
    CppNames all = names;
    std::string code;
    for (const auto& t : cse.temporaries) {
      all.emplace(t.name, t.name.get_name());
      code += t.name.get_name() + " = " + cpp_expression(t.value, all) + ";\n";
    }
    for (const auto& o : cse.outputs) code += cpp_expression(o, all) + ";\n";
    return code;
  };
  EXPECT_EQ(emitted(created_forwards()), emitted(created_backwards()));
  for (const Symbols& s : {created_forwards(), created_backwards()}) {
    const CppNames names{{s.m, "p.m"}, {s.d, "p.d"}, {s.I, "p.I"}};
    EXPECT_EQ(cpp_expression(s.m * pow(s.d, 2) + s.I, names), "p.I + (p.d*p.d)*p.m");
  }
}

// Squares of negative sample values are real: exact exponents must not be turned into floats
// (a float exponent goes through the complex logarithm and leaves an imaginary part ~1e-20).
TEST(CanonicalOrder, EvaluationOfEvenPowersOfNegativeValuesIsReal) {
  const symbol m("m"), r1("r1"), r2("r2");
  const GiNaC::exmap at{{m, GiNaC::numeric(2)}, {r1, GiNaC::numeric(67, 100)}, {r2, GiNaC::numeric(-3, 10)}};
  const ex v = canonical_evalf(m * pow(r1, 2) + m * pow(r2, 2), at);
  ASSERT_TRUE(GiNaC::is_a<GiNaC::numeric>(v));
  EXPECT_TRUE(GiNaC::ex_to<GiNaC::numeric>(v).is_real());
  EXPECT_NEAR(GiNaC::ex_to<GiNaC::numeric>(v).to_double(), 2 * (0.67 * 0.67 + 0.09), 1e-15);
}

// A long sum is printed as a tree of parenthesised halves (a chain of dependent additions would
// cost its length in latency): every term once, no run of more than 16 terms without a bracket.
TEST(CanonicalOrder, LongSumsArePrintedAsATree) {
  CppNames names;
  GiNaC::ex sum = 0;
  for (int i = 0; i < 40; ++i) {
    const GiNaC::symbol x("x" + std::to_string(i));
    names[x] = "x" + std::to_string(i);
    sum += x;
  }
  const std::string text = cpp_expression(sum, names);
  std::string flat;
  int longest = 0, run = 0;
  for (char ch : text) {
    if (ch == '(' || ch == ')') {
      run = 0;
      continue;
    }
    flat += ch;
    if (ch == '+') longest = std::max(longest, ++run);
  }
  EXPECT_LE(longest, 15) << text;
  EXPECT_NE(text.find('('), std::string::npos) << text;
  for (int i = 0; i < 40; ++i) {
    const std::string term = "x" + std::to_string(i);
    int count = 0;
    for (std::size_t at = 0; (at = (" " + flat + " ").find(" " + term + " ", at)) != std::string::npos; ++at) ++count;
    EXPECT_EQ(count, 1) << term << " in " << text;
  }
}

}  // namespace
}  // namespace pcdgen
