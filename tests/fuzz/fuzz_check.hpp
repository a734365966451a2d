// SPDX-License-Identifier: Apache-2.0
// What the fuzz targets assert beyond "no crash": a property that fails aborts, which libFuzzer
// records as a crash (and the corpus replay as a failed test), with the condition on stderr.
#pragma once
#include <cstdio>
#include <cstdlib>

#define FUZZ_CHECK(cond)                                                            \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::fprintf(stderr, "%s:%d: fuzz property failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                 \
    }                                                                               \
  } while (0)
