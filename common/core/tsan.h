#pragma once
// Happens-before annotations for ThreadSanitizer where the hand-off between threads is
// inside a library TSan cannot see (Debian's oneTBB is not built with TSan): release
// before handing data to a task, acquire in the task before using it, and the reverse on
// the way back. No-ops in other builds.
#if defined(__SANITIZE_THREAD__)
#include <sanitizer/tsan_interface.h>
#endif

namespace reyes {

inline void tsan_release(const void* addr) {
#if defined(__SANITIZE_THREAD__)
  __tsan_release(const_cast<void*>(addr));
#else
  (void)addr;
#endif
}

inline void tsan_acquire(const void* addr) {
#if defined(__SANITIZE_THREAD__)
  __tsan_acquire(const_cast<void*>(addr));
#else
  (void)addr;
#endif
}

}  // namespace reyes
