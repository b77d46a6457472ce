#include "hquad/trace/side_seed_walks.h"

#include "hquad/trace/gradient_flow.h"
#include "hquad/trace/isoline_flow.h"

namespace hquad {

SideSeedWalks::SideSeedWalks(const TriMesh& mesh, const VertexData<double>& u, const FaceData<Vec3>& g1,
                             Family family, double min_gradient)
    : m_(mesh), u_(u), g1_(g1), family_(family), min_gradient_(min_gradient) {}

SideSeedWalks::~SideSeedWalks() {
  stop_.store(true);
  // With one thread the helper task runs here for the first time: it sees
  // stop_ and returns at once.
  helper_.wait();
}

std::size_t SideSeedWalks::add(const SurfacePoint& point, double level, double h) {
  std::lock_guard<std::mutex> lock(mutex_);
  Walk& w = walks_.emplace_back();
  w.point = point;
  w.level = level;
  w.h = h;
  return walks_.size() - 1;
}

void SideSeedWalks::start() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (running_ || next_ == walks_.size()) return;
    running_ = true;
  }
  // The helper returns when it runs out of walks rather than waiting for
  // more, so it never blocks a thread (also not this one, should TBB run it
  // here inside some other wait); the next batch starts it again.
  helper_.run([this] { help(); });
}

void SideSeedWalks::help() {
  for (;;) {
    Walk* w = nullptr;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_.load() || next_ == walks_.size()) {
        running_ = false;
        return;
      }
      w = &walks_[next_++];
    }
    int expected = kPending;
    if (!w->state.compare_exchange_strong(expected, kClaimed)) continue;  // the placement took it
    try {
      w->ends = walk(*w);
    } catch (...) {
      // Left to the placement, which walks it again and meets the error itself.
      w->state.store(kPending);
      std::lock_guard<std::mutex> lock(mutex_);
      running_ = false;
      return;
    }
    w->state.store(kDone, std::memory_order_release);
  }
}

SideSeedWalks::Ends SideSeedWalks::ends(std::size_t id) {
  // Only this thread adds walks, so indexing needs no lock.
  Walk& w = walks_[id];
  int state = w.state.load(std::memory_order_acquire);
  if (state == kDone) return w.ends;
  if (state == kPending && w.state.compare_exchange_strong(state, kClaimed)) {
    w.ends = walk(w);
    w.state.store(kDone, std::memory_order_release);
    return w.ends;
  }
  // The helper is walking it: walking it here too is as quick as waiting,
  // and never waits on a thread the system has put to sleep.
  return walk(w);
}

SideSeedWalks::Ends SideSeedWalks::walk(const Walk& w) const {
  Ends out;
  TraceOptions opt;
  opt.max_length = w.h;
  opt.min_gradient = min_gradient_;
  if (family_ == Family::Gradient) {
    // Along the isoline through the point, both ways.
    const Index e = w.point.element;
    if (!level_crosses(u_[m_.from(e)], u_[m_.to(e)], w.level)) return out;
    const SurfacePoint start = SurfacePoint::on_edge(m_, e, level_parameter(m_, u_, e, w.level));
    const Index sides[2] = {e, m_.twin(e)};
    for (int k = 0; k < 2; ++k) {
      if (sides[k] == kInvalid) continue;
      const FlowLine l = trace_isoline_half(m_, u_, start, w.level, sides[k], opt);
      if (l.end_reason == StopReason::MaxLength) out[k] = l.points.back();
    }
  } else {
    const int signs[2] = {+1, -1};
    for (int k = 0; k < 2; ++k) {
      const FlowLine l = trace_gradient(m_, u_, g1_, w.point, signs[k], opt);
      if (l.end_reason == StopReason::MaxLength) out[k] = l.points.back();
    }
  }
  return out;
}

}  // namespace hquad
