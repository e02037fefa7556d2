// The C++ self-tests' one assertion: CHECK(cond) reports a failed condition with its file and
// line on stderr and counts it; each test's main returns failures != 0 (run by ctest, also
// under ASan/UBSan in CI).
#pragma once

#include <cstdio>

static int failures = 0;
#define CHECK(cond)                                                                  \
  do {                                                                               \
    if (!(cond)) {                                                                   \
      std::fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                                    \
    }                                                                                \
  } while (0)
