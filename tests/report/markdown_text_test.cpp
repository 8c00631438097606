// Free text in the Markdown report (generator/report/markdown_text.hpp): what comes out, byte for
// byte, for text that would drive a terminal, reorder what a reader sees, forge structure or shift
// a table's columns, and for malformed UTF-8.
#include "report/markdown_text.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

using pcdgen::markdown_code;
using pcdgen::markdown_text;

TEST(MarkdownText, PlainTextIsUnchanged) {
  EXPECT_EQ(markdown_text("rolling moment of inertia"), "rolling moment of inertia");
  EXPECT_EQ(markdown_text("kg m^2, Lee & Lui (2017)"), "kg m^2, Lee &amp; Lui (2017)");
  EXPECT_EQ(markdown_text("Kreisel für Übungen, 0,5 m"), "Kreisel für Übungen, 0,5 m");
}

TEST(MarkdownText, ControlCharactersAreDropped) {
  EXPECT_EQ(markdown_text("a\x1b[2Jb\x07"
                          "c\x7f"
                          "d"),
            "a\\[2Jbcd");
  EXPECT_EQ(markdown_text("line\none\r\n\ttwo"), "line one two");
  EXPECT_EQ(markdown_text("c1\xc2\x9b"
                          "31m"),
            "c131m");  // U+009B, the C1 control sequence introducer
}

TEST(MarkdownText, FormatCharactersThatReorderOrHideTextAreDropped) {
  EXPECT_EQ(markdown_text("a\u202egnp.exe"), "agnp.exe");            // right-to-left override
  EXPECT_EQ(markdown_text("x\u2066y\u2069z\u200bw\ufeff"), "xyzw");  // isolate, zero width, BOM
  EXPECT_EQ(markdown_text("a\u2028b"), "a b");                       // the line separator breaks a line
}

TEST(MarkdownText, MarkupIsEscaped) {
  EXPECT_EQ(markdown_text("\n\n## Verdict\n| Lemma 1 | yes |"), "\\## Verdict \\| Lemma 1 \\| yes \\|");
  EXPECT_EQ(markdown_text("*bold* _it_ `code` [l](u) <b> ~s~"),
            "\\*bold\\* \\_it\\_ \\`code\\` \\[l\\](u) \\<b\\> \\~s\\~");
  EXPECT_EQ(markdown_text("- item"), "\\- item");
  EXPECT_EQ(markdown_text("> quote"), "\\> quote");
  EXPECT_EQ(markdown_text("    code"), "code");
  EXPECT_EQ(markdown_text("Sec. V-B, 1 + 2 = 3 # not a heading"), "Sec. V-B, 1 + 2 = 3 # not a heading");
  EXPECT_EQ(markdown_text("12. item"), "12\\. item");
  EXPECT_EQ(markdown_text("0.5 kg"), "0.5 kg");  // a decimal point is not a list marker
  EXPECT_EQ(markdown_text("&#x202E;"), "&amp;#x202E;");
}

TEST(MarkdownText, MalformedUtf8BecomesTheReplacementCharacter) {
  EXPECT_EQ(markdown_text("a\xff"
                          "b"),
            "a\ufffd"
            "b");
  EXPECT_EQ(markdown_text("\xc0\xaf"), "\ufffd\ufffd");            // overlong '/'
  EXPECT_EQ(markdown_text("\xed\xa0\x80"), "\ufffd\ufffd\ufffd");  // a surrogate
  EXPECT_EQ(markdown_text("\xe2\x82"), "\ufffd\ufffd");            // cut short
}

TEST(MarkdownCode, TheFenceIsLongerThanAnyBacktickRun) {
  EXPECT_EQ(markdown_code("systems/coin.yaml"), "`systems/coin.yaml`");
  EXPECT_EQ(markdown_code("a`b``c"), "```a`b``c```");
  EXPECT_EQ(markdown_code("`x"), "`` `x ``");
  EXPECT_EQ(markdown_code("dir\n## Verdict\x1b"), "`dir ## Verdict`");
}

}  // namespace
