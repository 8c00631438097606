// exam_: the spec expression parser: syntax, exact numbers, and error columns.
#include "symbolic/expression_parser.hpp"

#include <gtest/gtest.h>

#include "symbolic/simplify.hpp"

namespace pcdgen {
namespace {

struct ParserTest : ::testing::Test {
  GiNaC::symbol x{"x"}, th{"theta"};
  SymbolTable table{{{"x", x}, {"theta", th}}, {}};
  GiNaC::ex parse(const std::string& text, int column = 10) {
    return parse_expression({text, {"spec.yaml", 3, column}, {}}, table);
  }
  SpecError error_of(const std::string& text) {
    try {
      parse(text);
    } catch (const SpecError& e) {
      return e;
    }
    ADD_FAILURE() << "no error for '" << text << "'";
    return SpecError({}, "");
  }
};

TEST_F(ParserTest, PrecedenceAndAssociativity) {
  EXPECT_TRUE(is_zero_exactly(parse("-x^2") + GiNaC::pow(x, 2)));
  EXPECT_TRUE(is_zero_exactly(parse("2^3^2") - 512));
  EXPECT_TRUE(is_zero_exactly(parse("x**2/2*3") - GiNaC::numeric(3, 2) * GiNaC::pow(x, 2)));
  EXPECT_TRUE(is_zero_exactly(parse("1 - 2 - 3") + 4));
}

TEST_F(ParserTest, DecimalsAreExactRationals) {
  EXPECT_TRUE(parse("0.1").is_equal(GiNaC::numeric(1, 10)));
  EXPECT_TRUE(parse("1.5e-3").is_equal(GiNaC::numeric(3, 2000)));
  EXPECT_TRUE(parse("2E2").is_equal(GiNaC::numeric(200)));
}

TEST_F(ParserTest, FunctionsAndPi) {
  EXPECT_TRUE(is_zero_exactly(parse("sin(theta)^2 + cos(theta)^2") - 1));
  EXPECT_TRUE(parse("pi").is_equal(GiNaC::Pi));
  EXPECT_TRUE(is_zero_exactly(parse("sqrt(4)") - 2));
}

TEST_F(ParserTest, ErrorsNameTheColumn) {
  const SpecError unknown = error_of("x + zz*2");
  EXPECT_EQ(unknown.where().line, 3);
  EXPECT_EQ(unknown.where().column, 14);  // 'zz' is at offset 4 of an expression at column 10
  EXPECT_NE(unknown.message().find("undefined symbol 'zz'"), std::string::npos);
  EXPECT_EQ(error_of("(x + 1").where().column, 10);
  EXPECT_EQ(error_of("x + * 2").where().column, 14);
  EXPECT_NE(error_of("foo(x)").message().find("unknown function"), std::string::npos);
  EXPECT_NE(error_of("x / 0").message().find("division by zero"), std::string::npos);
  EXPECT_NE(error_of("sin x").message().find("needs an argument"), std::string::npos);
  EXPECT_EQ(error_of("x 2").where().column, 12);
}

// The limits of docs/spec-format.md: at the limit accepted, beyond it a located error naming it;
// nothing huge is computed on the way (9^9^9 would take minutes).
TEST_F(ParserTest, LimitsAreEnforcedAtTheirBounds) {
  EXPECT_NO_THROW(parse("x^64"));
  EXPECT_NO_THROW(parse("x^(-64)"));
  EXPECT_NO_THROW(parse("x^(63/64)"));
  EXPECT_NE(error_of("x^65").message().find("--limit exponent=N"), std::string::npos);
  EXPECT_NE(error_of("x^(1/65)").message().find("--limit exponent=N"), std::string::npos);
  EXPECT_EQ(error_of("1 + x^(10^7)").where().column, 14);  // at the power's base
  EXPECT_NE(error_of("x^(theta + 100)").message().find("--limit exponent=N"), std::string::npos);
  EXPECT_NO_THROW(parse("10^300"));
  std::string product = "x";
  for (int k = 1; k < 65; ++k) product += "*x";  // x^65 without a '^'
  EXPECT_NE(error_of(product).message().find("exponent 65 once its products are collected"), std::string::npos);
}

TEST_F(ParserTest, NumbersStayInRange) {
  EXPECT_NE(error_of("2^(10^9)").message().find("301029995 decimal digits"), std::string::npos);
  EXPECT_NE(error_of("9^9^9").message().find("369693099 decimal digits"), std::string::npos);
  EXPECT_NE(error_of("10^301").message().find("--limit number-exponent=N"), std::string::npos);
  EXPECT_NE(error_of("1e200*1e200").message().find("--limit number-exponent=N"), std::string::npos);
  EXPECT_NO_THROW(parse("1^(10^9) + (-1)^(10^9)"));  // no digits at all
}

TEST_F(ParserTest, AngleMultiplesAndExpansionAreBounded) {
  EXPECT_NO_THROW(parse("sin(64*theta) + cos(theta/64 + 1)"));
  EXPECT_NE(error_of("sin(65*theta)").message().find("--limit angle-multiple=N"), std::string::npos);
  EXPECT_NE(error_of("cos(theta + 100*x)").message().find("multiple 100"), std::string::npos);
  EXPECT_NO_THROW(parse("(x + theta + 1)^61"));          // C(63, 2) = 1953 terms
  const SpecError big = error_of("(x + theta + 1)^62");  // 2016
  EXPECT_NE(big.message().find("about 2016 terms"), std::string::npos) << big.message();
  EXPECT_EQ(big.where().column, 10);
}

TEST(Diagnostic, OneLineAndShort) {
  const SpecError e({"a\nb.yaml", 2, 3}, "bad name 'x\ny\t\x01' in '" + std::string(5000, 'z') + "'");
  const std::string text = e.what();
  EXPECT_EQ(text.find('\n'), std::string::npos) << text;
  EXPECT_EQ(text.rfind("a\\nb.yaml:2:3: error: bad name 'x\\ny\\t\\x01' in 'zzz", 0), 0u) << text;
  EXPECT_NE(text.find("…"), std::string::npos);
  EXPECT_LT(text.size(), 300u);
}

}  // namespace
}  // namespace pcdgen
