#pragma once
// The content hash of pcdgen: SHA-256 (OpenSSL's libcrypto), as lowercase hex. One hash for one
// identity everywhere: the spec stamp of reports and generated headers (equal to `sha256sum` of
// the spec file), the simulator cache's keys and records, and the Python build cache.
#include <string>

namespace pcdgen {

std::string content_hash(const std::string& bytes);
std::string file_hash(const std::string& path);  // throws std::runtime_error if unreadable

}  // namespace pcdgen
