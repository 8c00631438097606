#pragma once
// Errors that point into a spec file. Every user-facing failure carries the file, the 1-based
// line and column it refers to (0 where unknown), and a message that names the problem.
// A diagnostic is exactly one line however hostile the spec: control characters in names, keys
// and paths are escaped (\n, \t, \x1b), and quoted expressions are shortened to about 200
// characters (the middle elided with "…"), so a 200 KB expression is not repeated in full.
#include <stdexcept>
#include <string>
#include <vector>

namespace pcdgen {

struct SourceLocation {
  std::string file;
  int line = 0;    // 1-based; 0 = the whole file
  int column = 0;  // 1-based; 0 = the whole line

  // "file:line:col" (omitting unknown parts), the prefix compilers use, so editors can jump to it.
  std::string str() const;
  SourceLocation shifted(int columns) const;
};

// Text for a one-line message: control characters (and DEL) as C escapes, nothing else changed.
std::string escape_control(const std::string& text);
// At most `limit` bytes (plus the ellipsis): the beginning and the end, the middle replaced by "…".
// Cuts only between UTF-8 characters.
std::string elide_middle(const std::string& text, std::size_t limit = 200);

class SpecError : public std::runtime_error {
 public:
  SpecError(SourceLocation where, const std::string& message);
  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

// All the errors found in one pass over a spec (model building, decomposition, control terms),
// thrown together so a user fixes a file at once; what() is one diagnostic per line.
class SpecErrors : public std::runtime_error {
 public:
  explicit SpecErrors(std::vector<SpecError> errors);
  const std::vector<SpecError>& errors() const { return errors_; }

 private:
  std::vector<SpecError> errors_;
};

}  // namespace pcdgen
