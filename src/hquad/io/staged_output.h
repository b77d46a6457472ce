#pragma once
// Several output files written as one: either every file of a run reaches
// its path, or none does and what was there before stays as it was.
#include <string>
#include <string_view>
#include <vector>

namespace hquad {

/// Files staged beside their targets and renamed into place together.
/// add() writes the bytes to a hidden temporary in the target's folder (so
/// the rename stays on one file system) and flushes it; commit() renames
/// every temporary over its target. Destroyed before commit() (a later step
/// failed), it removes the temporaries and leaves every target untouched.
/// Throws IoError naming the path when a temporary cannot be written or
/// renamed; then the temporaries still staged are removed too.
class StagedOutput {
 public:
  StagedOutput() = default;
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;
  ~StagedOutput();

  /// Stages `content` for `path`. A path staged twice keeps the later content.
  void add(const std::string& path, std::string_view content);
  /// Renames every staged file into place, in the order added.
  void commit();
  /// Number of files staged and not yet committed.
  std::size_t size() const { return staged_.size(); }

 private:
  struct Staged {
    std::string path, tmp;
  };
  void discard() noexcept;
  std::vector<Staged> staged_;
};

}  // namespace hquad
