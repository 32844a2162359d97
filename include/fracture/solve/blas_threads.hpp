#pragma once
// One BLAS thread for fracture's factorizations and solves. OpenBLAS runs level-3 kernels on a
// thread per core by default: their split of a product changes its rounding, so the factor, and
// with it the pieces, would depend on the machine (measured: the default drop's hash differs
// between OPENBLAS_NUM_THREADS=1 and 2), and its idle threads spin on the cores fracture's own
// workers need (the default drop's hull phase: 28 ms with one BLAS thread, 52 ms with two).
// fracture's parallelism is its Executor; BLAS stays on the calling thread. A BLAS other than
// OpenBLAS (reference, BLIS) is left alone: the weak reference is null then.

#include <mutex>

#if defined(__GNUC__) && !defined(_WIN32)
extern "C" void openblas_set_num_threads(int) __attribute__((weak));
#endif

namespace fracture::detail {

/// Sets OpenBLAS to one thread, once per process (before the first factorization: changing it
/// while another thread is inside BLAS is a race). A program that wants BLAS threads for its own
/// work may set them again afterwards, at the price above.
inline void use_one_blas_thread() {
#if defined(__GNUC__) && !defined(_WIN32)
  static std::once_flag once;
  std::call_once(once, [] {
    if (openblas_set_num_threads) openblas_set_num_threads(1);
  });
#endif
}

}  // namespace fracture::detail
