#pragma once

// Function multiversioning for the hot loops (docs/PERFORMANCE.md): GCC builds one clone per
// instruction set and picks one at load time. Clang 16 leaves the Eigen templates such a clone
// calls undefined at link time (seen building the fuzz preset, docs/RELIABILITY.md), so with
// Clang each function is built once, for the default target.
#if defined(__clang__)
#define TESSERA_TARGET_CLONES(...)
#else
#define TESSERA_TARGET_CLONES(...) __attribute__((target_clones(__VA_ARGS__)))
#endif
