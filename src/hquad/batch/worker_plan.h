#pragma once
// How many worker processes a batch runs at once and how many threads each
// gets, from the cores it may use and `--jobs`.
#include <cstddef>

namespace hquad::batch {

struct WorkerPlan {
  std::size_t workers = 1;             ///< processes at once
  std::size_t threads_per_worker = 1;  ///< each worker's `--threads`
};

/// `cores`: the threads the batch may use (`hquad --threads N batch` gives N;
/// else the cores of this process's CPU affinity, which a Slurm task's
/// cpuset narrows). `jobs`: `--jobs`, 0 = one worker per core. Each worker
/// gets its share, at least one thread, so `--threads 4 --jobs 2` runs two
/// workers of two threads. Outputs do not depend on either.
WorkerPlan plan_workers(std::size_t cores, std::size_t jobs);

/// The threads this process may run on: TBB's allowed parallelism, which
/// follows the CPU affinity mask and any active tbb::global_control limit
/// (what `hquad --threads N` sets).
std::size_t usable_cores();

}  // namespace hquad::batch
