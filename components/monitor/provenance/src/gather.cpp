#include "scara/provenance/gather.hpp"

#include <climits>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <Eigen/Core>
#include <openssl/evp.h>
#include <unistd.h>

namespace scara::provenance {

namespace {

bool shell_safe(char c) {
  // shlex.quote's safe set: \w (ASCII) and @%+=:,./-
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
         std::strchr("_@%+=:,./-", c) != nullptr;
}

std::string shell_quote(const std::string& word) {
  bool safe = !word.empty();
  for (const char c : word) safe = safe && c != '\0' && shell_safe(c);
  if (safe) return word;
  std::string quoted = "'";
  for (const char c : word) {
    if (c == '\'') {
      quoted += "'\"'\"'";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

struct DigestContextFree {
  void operator()(EVP_MD_CTX* context) const { EVP_MD_CTX_free(context); }
};
using DigestContext = std::unique_ptr<EVP_MD_CTX, DigestContextFree>;

DigestContext new_sha256_context() {
  DigestContext context(EVP_MD_CTX_new());
  if (!context || EVP_DigestInit_ex(context.get(), EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256: OpenSSL could not start a digest");
  }
  return context;
}

std::string finish_hex(EVP_MD_CTX* context) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_DigestFinal_ex(context, digest, &length) != 1) throw std::runtime_error("SHA-256: OpenSSL could not finish");
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 0x0f];
  }
  return hex;
}

std::string host_name() {
  char name[HOST_NAME_MAX + 1] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

// The compiler that built this file, which is the one that built the binary (one toolchain per build).
std::string compiler_version() {
#if defined(__clang__)
  return std::string("Clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("GCC ") + __VERSION__;
#else
  return "unknown";
#endif
}

std::string eigen_version() {
  return std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
         std::to_string(EIGEN_MINOR_VERSION);
}

}  // namespace

std::string shell_join(const std::vector<std::string>& words) {
  std::string line;
  for (const std::string& word : words) {
    if (!line.empty()) line += ' ';
    line += shell_quote(word);
  }
  return line;
}

std::string utc_iso8601(std::chrono::system_clock::time_point when) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(when);
  std::tm utc{};
  ::gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

ProcessStart process_start(int argc, const char* const* argv) {
  ProcessStart start;
  start.started_utc = utc_iso8601(std::chrono::system_clock::now());
  const char* launched_as = std::getenv(kCommandLineVariable);
  if (launched_as != nullptr && *launched_as != '\0') {
    start.command_line = launched_as;
  } else {
    start.command_line = shell_join(std::vector<std::string>(argv, argv + argc));
  }
  return start;
}

std::string sha256_hex(std::string_view bytes) {
  const DigestContext context = new_sha256_context();
  if (EVP_DigestUpdate(context.get(), bytes.data(), bytes.size()) != 1) throw std::runtime_error("SHA-256: update failed");
  return finish_hex(context.get());
}

std::string sha256_file_hex(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) throw std::runtime_error("cannot read scenario file '" + path + "' to hash it: " + std::strerror(errno));
  const DigestContext context = new_sha256_context();
  char block[65536];
  std::size_t n = 0;
  while ((n = std::fread(block, 1, sizeof block, file.get())) > 0) {
    if (EVP_DigestUpdate(context.get(), block, n) != 1) throw std::runtime_error("SHA-256: update failed");
  }
  if (std::ferror(file.get())) {
    throw std::runtime_error("cannot read scenario file '" + path + "' to hash it: " + std::strerror(errno));
  }
  return finish_hex(context.get());
}

Provenance gather(const ProcessStart& start, const std::string& scenario_path, const std::vector<std::string>& overrides) {
  Provenance p;
  p.scenario_file = std::filesystem::absolute(scenario_path).lexically_normal().string();
  p.scenario_sha256 = sha256_file_hex(scenario_path);
  p.overrides = overrides;
  const BuildCommit commit = build_commit();
  p.commit = commit.id;
  p.commit_dirty = commit.dirty;
  p.command_line = start.command_line;
  p.eigen = eigen_version();
  p.compiler = compiler_version();
  p.host = host_name();
  p.started_utc = start.started_utc;
  return p;
}

}  // namespace scara::provenance
