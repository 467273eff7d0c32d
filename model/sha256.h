#pragma once
// SHA-256 (FIPS 180-4) of a byte string, as 64 lowercase hex digits: the
// fingerprint under which every output file stores the model files its runs
// used (docs/schema.md, "Model files"). No crypto library is linked for this
// one use; tests/model/test_sha256.cpp checks the standard test vectors.
#include <string>

namespace lwr {

std::string sha256Hex(const std::string& bytes);

}  // namespace lwr
