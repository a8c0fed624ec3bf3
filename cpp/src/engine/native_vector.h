// The target's vector registers, for code written with GCC vector extensions. A vector wider than one
// register is not lowered to several: GCC keeps it in memory and moves it through the stack for every
// operation (on AVX2 this made the dense layers 20x and the neighbour scan several times slower than on
// AVX-512). Such code sizes its vectors from kNativeVectorBytes.
#pragma once

namespace swarm {

#if defined(__AVX512F__)
constexpr int kNativeVectorBytes = 64, kVectorRegisters = 32;  // zmm
#elif defined(__AVX__)
constexpr int kNativeVectorBytes = 32, kVectorRegisters = 16;  // ymm
#else
constexpr int kNativeVectorBytes = 16, kVectorRegisters = 16;  // xmm (baseline x86-64)
#endif

// The widest vector of doubles one register holds, as a GCC vector extension type: arithmetic,
// comparisons giving masks and `mask ? a : b` on it are single vector instructions.
constexpr int kNativeDoubles = kNativeVectorBytes / sizeof(double);  // 8, 4 or 2
typedef double NativeDoubles __attribute__((vector_size(kNativeVectorBytes)));

}  // namespace swarm
