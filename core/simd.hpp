// Runtime dispatch for hot loops. The project builds for x86-64-v2 (runs on
// any x86-64 machine of the last decade); a function marked
// CENTRIST_MULTIVERSION is compiled again for AVX2 and AVX-512 (x86-64-v4)
// and the best version is chosen when the program starts (GCC/Clang
// target_clones).
//
// Use it on plain element-wise loops that the compiler vectorises (no
// Eigen inside). Integer loops then give identical results on every
// machine; float loops do too as long as they have no reduction (GCC does
// not reorder float additions without -ffast-math).
//
//   CENTRIST_MULTIVERSION
//   void add_min(const std::uint16_t* c, std::uint16_t x, std::uint32_t* acc, int n);
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(CENTRIST_NO_MULTIVERSION)
#define CENTRIST_MULTIVERSION __attribute__((target_clones("default", "avx2", "arch=x86-64-v4")))
#else
#define CENTRIST_MULTIVERSION
#endif
