#pragma once
// A stable content hash (FNV-1a, 64 bit, hex) of a spec file: it identifies the input that a
// report or generated file came from. Not cryptographic; it only detects change.
#include <string>

namespace pcdgen {

std::string content_hash(const std::string& bytes);
std::string file_hash(const std::string& path);  // throws std::runtime_error if unreadable

}  // namespace pcdgen
