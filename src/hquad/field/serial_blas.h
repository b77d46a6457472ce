#pragma once
// Runs the BLAS calls of the direct solvers on one thread, so that their
// results do not depend on the number of CPUs.
//
// CHOLMOD's supernodal factorisation and UMFPACK call dense BLAS kernels
// (dgemm, dsyrk, dtrsm) on their fronts. A threaded BLAS (OpenBLAS, BLIS,
// MKL) splits those products by its own thread count, which it takes from the
// CPUs the process may run on, not from hquad's --threads; a different split
// sums in another order, and the field, and so the remesh, changes in the
// last bits (a sphere remeshed under `taskset -c 0` and on two CPUs gave 1983
// against 2042 vertices). hquad's own parallel loops are deterministic by
// construction; this makes the direct solvers so too.

namespace hquad {

/// While at least one SerialBlas lives (in any thread), the BLAS the process
/// loaded runs on one thread; when the last one ends, the BLAS thread count the
/// process had before is restored. Handles OpenBLAS, BLIS and MKL, found at run
/// time (a single-threaded reference BLAS needs nothing). Never throws.
/// The BLAS thread count is process state, so a program that calls BLAS from
/// another thread while hquad factorises gets one thread there too.
class SerialBlas {
 public:
  SerialBlas() noexcept;
  ~SerialBlas();
  SerialBlas(const SerialBlas&) = delete;
  SerialBlas& operator=(const SerialBlas&) = delete;
};

/// The thread count the loaded BLAS would use now (1 when it is unthreaded or
/// not one of those above). For tests.
int blas_thread_count() noexcept;

}  // namespace hquad
