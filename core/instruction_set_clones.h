// FXT_INSTRUCTION_SET_CLONES: a function compiled once per instruction set (AVX-512, AVX2,
// baseline x86-64), the best one picked when the program is loaded (an ifunc resolver).
#pragma once

// Not under ThreadSanitizer: the resolvers run before its runtime is up and crash in
// instrumented code (the `tsan` preset), so there every call takes the baseline code.
#if defined(__SANITIZE_THREAD__)
#define FXT_INSTRUCTION_SET_CLONES
#else
#define FXT_INSTRUCTION_SET_CLONES __attribute__((target_clones("default", "avx2", "avx512f")))
#endif
