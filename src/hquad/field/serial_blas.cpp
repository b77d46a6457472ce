#include "hquad/field/serial_blas.h"

#include <dlfcn.h>

#include <cstdint>
#include <mutex>

namespace hquad {

namespace {

// The BLAS is found through the symbols of the loaded libraries, not linked by
// name: Debian picks the implementation behind libblas.so.3 through its
// alternatives, so the one hquad runs with is known only at run time.
template <class F>
F lookup(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_DEFAULT, name));
}

// The thread-count calls of one BLAS; BLIS counts in its 64-bit dim_t, the
// others in int, so each keeps its own signature.
struct BlasControl {
  int (*get_int)() = nullptr;
  void (*set_int)(int) = nullptr;
  std::int64_t (*get_dim)() = nullptr;
  void (*set_dim)(std::int64_t) = nullptr;

  bool found() const { return (get_int && set_int) || (get_dim && set_dim); }
  int get() const { return get_int ? get_int() : int(get_dim()); }
  void set(int n) const {
    if (set_int)
      set_int(n);
    else
      set_dim(n);
  }
};

BlasControl find_blas() {
  BlasControl c;
  // OpenBLAS (pthread and OpenMP builds alike).
  c.get_int = lookup<int (*)()>("openblas_get_num_threads");
  c.set_int = lookup<void (*)(int)>("openblas_set_num_threads");
  if (c.found()) return c;
  // MKL.
  c.get_int = lookup<int (*)()>("mkl_get_max_threads");
  c.set_int = lookup<void (*)(int)>("mkl_set_num_threads");
  if (c.found()) return c;
  // BLIS.
  c = {};
  c.get_dim = lookup<std::int64_t (*)()>("bli_thread_get_num_threads");
  c.set_dim = lookup<void (*)(std::int64_t)>("bli_thread_set_num_threads");
  if (c.found()) return c;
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
  if (s.live++ == 0 && s.blas.found()) {
    s.saved = s.blas.get();
    if (s.saved != 1) s.blas.set(1);
  }
}

SerialBlas::~SerialBlas() {
  GuardState& s = guard_state();
  const std::lock_guard<std::mutex> lock(s.mutex);
  if (--s.live == 0 && s.blas.found() && s.saved != 1) s.blas.set(s.saved);
}

int blas_thread_count() noexcept {
  const BlasControl& b = guard_state().blas;
  return b.found() ? b.get() : 1;
}

}  // namespace hquad
