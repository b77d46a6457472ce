#include "hquad/batch/worker_plan.h"

#include <tbb/global_control.h>

#include <algorithm>

namespace hquad::batch {

WorkerPlan plan_workers(std::size_t cores, std::size_t jobs) {
  WorkerPlan p;
  cores = std::max<std::size_t>(1, cores);
  p.workers = jobs > 0 ? jobs : cores;
  p.threads_per_worker = std::max<std::size_t>(1, cores / p.workers);
  return p;
}

std::size_t usable_cores() {
  // Not std::thread::hardware_concurrency(): it counts every core of the
  // node, so a Slurm task pinned to 2 of 64 cores would start 64 workers.
  return std::max<std::size_t>(1, tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

}  // namespace hquad::batch
