// The content hash is SHA-256: FIPS 180-4's test vectors (NIST's "SHA256ShortMsg" examples and
// the million-'a' message), bytes that are not text, and the file hash equal to the bytes' hash.
#include "io/content_hash.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace pcdgen {
namespace {

TEST(content_hash, Fips180Vectors) {
  EXPECT_EQ(content_hash(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(content_hash("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(content_hash("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(content_hash(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(content_hash, EveryByteCounts) {
  // NUL bytes and a one-bit change: the hash covers the bytes, not a C string.
  const std::string with_nul("a\0b", 3);
  EXPECT_NE(content_hash(with_nul), content_hash("a"));
  EXPECT_NE(content_hash("spec: 1\n"), content_hash("spec: 0\n"));
  EXPECT_EQ(content_hash(with_nul).size(), 64u);
}

TEST(content_hash, FileHashIsTheBytesHash) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("pcdgen-content-hash-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  static constexpr char raw[] = "parameters:\n  g: 9.81\n\xff\x00\x01";
  const std::string bytes(raw, sizeof raw - 1);
  {
    std::ofstream f(dir / "spec.yaml", std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  EXPECT_EQ(file_hash((dir / "spec.yaml").string()), content_hash(bytes));
  EXPECT_THROW(file_hash((dir / "missing.yaml").string()), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pcdgen
