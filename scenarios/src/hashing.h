#pragma once
// Content hashes of the scenarios module (internal): what the suite runner's stage stamps and
// glassbench render's resume check compare.

#include <memory>
#include <string>
#include <string_view>

#include <openssl/evp.h>

namespace glassbench::scenarios::internal {

// SHA-256 (OpenSSL) of everything added, as hex.
class Hasher {
 public:
  Hasher();
  // Length first, so that ("ab", "c") and ("a", "bc") differ.
  Hasher& Add(std::string_view text);
  std::string Hex();

 private:
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx_;
};

// The program's version: its release number and the hash of its own executable, so that any
// rebuilt program (another commit, other compiler flags) counts as a change.
const std::string& ProgramHash();

}  // namespace glassbench::scenarios::internal
