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

}  // namespace
}  // namespace pcdgen
