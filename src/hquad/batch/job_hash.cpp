// FNV-1a over the job's words and files: fast, stable across machines and
// compilers (no std::hash, whose values are the library's choice), and
// plenty for telling "same job" from "changed job" (not a security hash).
#include "hquad/batch/job_hash.h"

#include <cstdint>
#include <cstdio>
#include <fstream>


namespace hquad::batch {
namespace {

constexpr std::uint64_t kOffset = 1469598103934665603ull;
constexpr std::uint64_t kPrime = 1099511628211ull;

void mix(std::uint64_t& h, const char* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= kPrime;
  }
}

// Each item ends with a separator byte, so ("ab", "c") and ("a", "bc")
// differ.
void mix_item(std::uint64_t& h, const std::string& s) {
  mix(h, s.data(), s.size());
  mix(h, "\0", 1);
}

}  // namespace

std::string job_hash(const std::vector<std::string>& words, const std::vector<std::string>& files) {
  std::uint64_t h = kOffset;
  for (const std::string& w : words) mix_item(h, w);
  for (const std::string& f : files) {
    std::ifstream in(f, std::ios::binary);
    if (!in) {
      mix_item(h, "<unreadable " + f + ">");
      continue;
    }
    char buf[1 << 16];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) mix(h, buf, static_cast<std::size_t>(in.gcount()));
    mix(h, "\0", 1);
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

}  // namespace hquad::batch
