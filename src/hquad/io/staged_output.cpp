#include "hquad/io/staged_output.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <system_error>

#include "hquad/errors.h"

namespace hquad {
namespace {

[[noreturn]] void throw_write_error(const std::string& path, int err) {
  throw IoError("cannot write '" + path + "': " + std::generic_category().message(err));
}

// Writes `content` to a new hidden file beside `path` and returns its name.
// The name has the same shape as write_file_atomically's temporaries, so a
// crash leaves the same kind of dot file whichever writer ran.
std::string write_temporary(const std::string& path, std::string_view content) {
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  if (base.empty() || base == "." || base == "..")
    throw IoError("cannot write '" + path + "': the path names a folder, not a file");
  static std::atomic<unsigned long> counter{0};
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    tmp = dir + "." + base.substr(0, 160) + ".stage" + std::to_string(::getpid()) + "-" +
          std::to_string(counter.fetch_add(1));
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) throw_write_error(path, errno);
  auto fail = [&](int err, bool close_fd) {
    if (close_fd) ::close(fd);
    ::unlink(tmp.c_str());
    throw_write_error(path, err);
  };
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const std::size_t chunk = std::min<std::size_t>(left, std::size_t{1} << 30);
    const ssize_t n = ::write(fd, p, chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(errno, true);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  // Flushed before any rename, so a crash during commit() never leaves a
  // target naming a partial file.
  if (::fsync(fd) != 0) fail(errno, true);
  if (::close(fd) != 0) fail(errno, false);
  return tmp;
}

}  // namespace

StagedOutput::~StagedOutput() { discard(); }

void StagedOutput::discard() noexcept {
  for (const Staged& s : staged_) ::unlink(s.tmp.c_str());
  staged_.clear();
}

void StagedOutput::add(const std::string& path, std::string_view content) {
  std::string tmp;
  try {
    tmp = write_temporary(path, content);
  } catch (...) {
    discard();
    throw;
  }
  for (Staged& s : staged_)
    if (s.path == path) {
      ::unlink(s.tmp.c_str());
      s.tmp = tmp;
      return;
    }
  staged_.push_back({path, tmp});
}

void StagedOutput::commit() {
  // Each rename replaces its target atomically. A rename cannot fail for a
  // reason the staging did not already rule out (same folder, file written),
  // short of the folder being changed under us; then the rest is discarded.
  for (std::size_t k = 0; k < staged_.size(); ++k) {
    if (::rename(staged_[k].tmp.c_str(), staged_[k].path.c_str()) != 0) {
      const int err = errno;
      const std::string path = staged_[k].path;
      staged_.erase(staged_.begin(), staged_.begin() + std::ptrdiff_t(k));
      discard();
      throw_write_error(path, err);
    }
  }
  staged_.clear();
}

}  // namespace hquad
