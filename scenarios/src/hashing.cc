#include "hashing.h"

#include <filesystem>
#include <system_error>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"

namespace glassbench::scenarios::internal {

Hasher::Hasher() : ctx_(EVP_MD_CTX_new(), EVP_MD_CTX_free) {
  if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1)
    throw Error("sha256", "OpenSSL cannot start a digest");
}

Hasher& Hasher::Add(std::string_view text) {
  const std::string length = std::to_string(text.size()) + ":";
  EVP_DigestUpdate(ctx_.get(), length.data(), length.size());
  EVP_DigestUpdate(ctx_.get(), text.data(), text.size());
  return *this;
}

std::string Hasher::Hex() {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  EVP_DigestFinal_ex(ctx_.get(), digest, &size);
  static const char* kHex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < size; ++i) {
    out += kHex[digest[i] >> 4];
    out += kHex[digest[i] & 15];
  }
  return out;
}

const std::string& ProgramHash() {
  static const std::string hash = [] {
    Hasher h;
    h.Add(GLASSBENCH_VERSION);
    std::error_code error;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
    if (!error) h.Add(datasets::ReadFileToString(exe));
    return h.Hex();
  }();
  return hash;
}

}  // namespace glassbench::scenarios::internal
