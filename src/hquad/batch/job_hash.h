#pragma once
// The hash that tells a batch whether a job's recorded output is still the
// one the same command would make: the job's words (the caller puts the
// program's version first, then the remesh command: input, output, options)
// and the content of every file the result depends on (the input mesh, a
// constraint file, a field file).
#include <string>
#include <vector>

namespace hquad::batch {

/// 64-bit FNV-1a of `words` and the bytes of `files`, as 16
/// lower-case hex digits. A file that cannot be read hashes as a marker
/// (its job fails, and is redone on the next run once the file is there).
/// Never throws for a missing file.
std::string job_hash(const std::vector<std::string>& words, const std::vector<std::string>& files);

}  // namespace hquad::batch
