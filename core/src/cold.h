// GAPLESS_COLD: a function that runs once per file or only for odd input (a
// message, a rarely used format, the report), optimised for size in the wasm
// build (its 600 KiB budget) and kept out of line so the attribute holds.
// Not for code whose loops run per sample or per frame. GCC (the native
// build) has no minsize and gets a plain function.
#pragma once

#if defined(__clang__)
#define GAPLESS_COLD __attribute__((cold, minsize, noinline))
#else
#define GAPLESS_COLD
#endif
