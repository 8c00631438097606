#pragma once
// Errors that point into a spec file. Every user-facing failure carries the file, the 1-based
// line and column it refers to (0 where unknown), and a message that names the problem.
#include <stdexcept>
#include <string>

namespace pcdgen {

struct SourceLocation {
  std::string file;
  int line = 0;    // 1-based; 0 = the whole file
  int column = 0;  // 1-based; 0 = the whole line

  // "file:line:col" (omitting unknown parts), the prefix compilers use, so editors can jump to it.
  std::string str() const;
  SourceLocation shifted(int columns) const;
};

class SpecError : public std::runtime_error {
 public:
  SpecError(SourceLocation where, const std::string& message);
  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

}  // namespace pcdgen
