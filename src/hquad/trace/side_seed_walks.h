#pragma once
// The walks from a placed line to the seeds on its sides (paper section 5.2:
// seeds at distance h along the orthogonal flow), computed ahead of need on
// another core. A walk follows the field alone and reads nothing the
// placement changes (the lines placed, the queue), so a helper task walks in
// the order the walks were asked for while the placement traces lines; the
// placement takes a walk's ends when it pops one of its seeds, walking
// itself where the helper has not finished it. Either way the ends are the
// same, so the net does not depend on the number of threads.
#include <array>
#include <atomic>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>

#include <tbb/task_group.h>

#include "hquad/trace/flow_line.h"

namespace hquad {

class SideSeedWalks {
 public:
  /// Walks of `family`'s seeds: a gradient line's seeds lie along the
  /// isoline through its point, an isoline's along the gradient line.
  /// `min_gradient` as TraceOptions::min_gradient. The arguments must outlive
  /// this object.
  SideSeedWalks(const TriMesh& mesh, const VertexData<double>& u, const FaceData<Vec3>& g1, Family family,
                double min_gradient);
  /// Stops the helper (walks not taken yet are dropped) and waits for it.
  ~SideSeedWalks();
  SideSeedWalks(const SideSeedWalks&) = delete;
  SideSeedWalks& operator=(const SideSeedWalks&) = delete;

  /// Asks for the two walks of length `h` from `point` (a point of a line of
  /// the family, on an edge; `level` its u) and returns their id. Call
  /// start() after a batch of them.
  std::size_t add(const SurfacePoint& point, double level, double h);
  /// Hands the walks asked for so far to the helper.
  void start();
  /// The two ends of walk `id` (none where a walk stopped short of h, or
  /// where the isoline does not cross the point's edge).
  std::array<std::optional<SurfacePoint>, 2> ends(std::size_t id);

 private:
  using Ends = std::array<std::optional<SurfacePoint>, 2>;
  enum State : int { kPending, kClaimed, kDone };
  struct Walk {
    SurfacePoint point;
    double level = 0;
    double h = 0;
    std::atomic<int> state{kPending};
    Ends ends;  // written by whoever claimed it, read after kDone
  };

  Ends walk(const Walk& w) const;
  void help();

  const TriMesh& m_;
  const VertexData<double>& u_;
  const FaceData<Vec3>& g1_;
  Family family_;
  double min_gradient_;
  // A deque keeps every walk in place while more are added. Only the
  // placement's thread adds; `mutex_` guards the container and the helper's
  // position in it.
  std::deque<Walk> walks_;
  std::mutex mutex_;
  std::size_t next_ = 0;       // the next walk the helper takes
  bool running_ = false;       // a helper task is queued or running
  std::atomic<bool> stop_{false};
  tbb::task_group helper_;
};

}  // namespace hquad
