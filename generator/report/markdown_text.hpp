#pragma once
// Free text from a spec (its description, a parameter's unit and description) and the spec's
// path, made safe to put into the Markdown report, which is also printed to terminals: no
// control character (an ESC sequence would drive the terminal, a newline could start a forged
// "## Verdict" section), no invisible format character (U+202E reverses what follows), no
// invalid UTF-8, and every character that Markdown would read as markup escaped, so the text
// renders as written and a '|' cannot shift a table's columns.
#include <string>

namespace pcdgen {

// The text with control and format characters dropped (line breaks and tabs become spaces),
// invalid UTF-8 as U+FFFD, and Markdown's markup characters backslash-escaped.
std::string markdown_text(const std::string& text);

// The text as an inline code span: control and format characters dropped as above, fenced by more
// backticks than it contains in a row.
std::string markdown_code(const std::string& text);

}  // namespace pcdgen
