// CPUID and XGETBV queries shared by the kernels that pick their instruction set at run time
// (dense_bf16.cc, dense_int8.cc).
#pragma once

#include <cstdint>

#include <cpuid.h>

namespace swarm {

// XCR0: the register state the OS saves on context switches (Intel SDM Vol. 1, 13.3).
inline uint64_t xgetbv0() {
  uint32_t lo, hi;
  __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
  return (static_cast<uint64_t>(hi) << 32) | lo;
}

// CPUID.1:ECX[27] OSXSAVE (XGETBV usable), and XCR0 has every bit of `mask`: 0x6 for YMM (SSE and AVX
// state), 0xE6 for ZMM (plus opmask and both halves of the AVX-512 state; SDM Vol. 1, 15.2).
inline bool os_saves(uint64_t mask) {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid(1, &a, &b, &c, &d) || !(c & (1u << 27))) return false;
  return (xgetbv0() & mask) == mask;
}

}  // namespace swarm
