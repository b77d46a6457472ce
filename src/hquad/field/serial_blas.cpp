#include "hquad/field/serial_blas.h"

#include <dlfcn.h>

#include <mutex>

namespace hquad {

namespace {

// The BLAS is found through the symbols of the loaded libraries, not linked by
// name: Debian picks the implementation behind libblas.so.3 through its
// alternatives, so the one hquad runs with is known only at run time.
using GetThreads = int (*)();
using SetThreads = void (*)(int);

struct BlasControl {
  GetThreads get = nullptr;
  SetThreads set = nullptr;
};

template <class F>
F lookup(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_DEFAULT, name));
}

BlasControl find_blas() {
  BlasControl c;
  // OpenBLAS (pthread and OpenMP builds alike).
  c.get = lookup<GetThreads>("openblas_get_num_threads");
  c.set = lookup<SetThreads>("openblas_set_num_threads");
  if (c.get && c.set) return c;
  // BLIS.
  c.get = lookup<GetThreads>("bli_thread_get_num_threads");
  c.set = lookup<SetThreads>("bli_thread_set_num_threads");
  if (c.get && c.set) return c;
  // MKL.
  c.get = lookup<GetThreads>("mkl_get_max_threads");
  c.set = lookup<SetThreads>("mkl_set_num_threads");
  if (c.get && c.set) return c;
  return {};
}

// One count of live guards for the process, as the BLAS thread count it
// protects is one for the process: the first guard saves and lowers it, the
// last restores it, so guards in several threads never restore it while
// another solver still factorises.
struct GuardState {
  std::mutex mutex;
  int live = 0;
  int saved = 1;
  BlasControl blas = find_blas();
};

GuardState& guard_state() {
  static GuardState state;
  return state;
}

}  // namespace

SerialBlas::SerialBlas() noexcept {
  GuardState& s = guard_state();
  const std::lock_guard<std::mutex> lock(s.mutex);
  if (s.live++ == 0 && s.blas.set) {
    s.saved = s.blas.get();
    if (s.saved != 1) s.blas.set(1);
  }
}

SerialBlas::~SerialBlas() {
  GuardState& s = guard_state();
  const std::lock_guard<std::mutex> lock(s.mutex);
  if (--s.live == 0 && s.blas.set && s.saved != 1) s.blas.set(s.saved);
}

int blas_thread_count() noexcept {
  const BlasControl& b = guard_state().blas;
  return b.get ? b.get() : 1;
}

}  // namespace hquad
