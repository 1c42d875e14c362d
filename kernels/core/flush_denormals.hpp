// Flush-to-zero and denormals-are-zero for the current thread while in scope.
// Embree asks for both in every thread that traces rays (each worker of a
// parallel body, not only the caller); the thread's old mode comes back after.
#pragma once

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace vantage::par {

class FlushDenormalsScope {
 public:
#if defined(__SSE__)
  FlushDenormalsScope() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }  // FTZ | DAZ
  ~FlushDenormalsScope() { _mm_setcsr(saved_); }
#endif
  FlushDenormalsScope(const FlushDenormalsScope&) = delete;
  FlushDenormalsScope& operator=(const FlushDenormalsScope&) = delete;

 private:
#if defined(__SSE__)
  unsigned saved_;
#endif
};

}  // namespace vantage::par
