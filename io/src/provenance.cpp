#include "wtim/io/provenance.h"

#include <openssl/evp.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <memory>

#include "wtim/version.h"  // generated: WTIM_GIT_COMMIT

namespace wtim {

namespace {

/// A file's digest through OpenSSL's EVP interface: a maintained SHA-256,
/// not a hand-written one.
bool digest_file(const std::string& path, unsigned char* out, unsigned int* out_len) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  const std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) return false;
  std::array<char, 1 << 16> buffer{};
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::streamsize n = in.gcount();
    if (n > 0 && EVP_DigestUpdate(ctx.get(), buffer.data(), static_cast<std::size_t>(n)) != 1) return false;
  }
  if (in.bad()) return false;
  return EVP_DigestFinal_ex(ctx.get(), out, out_len) == 1;
}

nlohmann::json file_json(const std::string& path) {
  if (path.empty()) return nullptr;
  nlohmann::json f{{"path", path}};
  const std::optional<std::string> sha = sha256_of_file(path);
  f["sha256"] = sha ? nlohmann::json(*sha) : nlohmann::json(nullptr);
  return f;
}

nlohmann::json data_json(const std::vector<std::string>& paths) {
  nlohmann::json list = nlohmann::json::array();
  for (const std::string& p : paths) list.push_back(file_json(p));
  return list;
}

}  // namespace

std::string version_string() { return std::string(WTIM_VERSION) + " (commit " + WTIM_GIT_COMMIT + ")"; }

std::optional<std::string> sha256_of_file(const std::string& path) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
  unsigned int len = 0;
  if (!digest_file(path, md.data(), &len)) return std::nullopt;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < len; ++i) {
    hex += kHex[md[i] >> 4];
    hex += kHex[md[i] & 0xF];
  }
  return hex;
}

nlohmann::json provenance_json(const ProvenanceInputs& in) {
  return {{"version", WTIM_VERSION},
          {"commit", WTIM_GIT_COMMIT},
          {"config", file_json(in.config_path)},
          {"data", data_json(in.data_paths)},
          {"seed", in.seed ? nlohmann::json(*in.seed) : nlohmann::json(nullptr)}};
}

}  // namespace wtim
