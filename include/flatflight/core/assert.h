#pragma once
// Programmer-error channel: a violated internal assumption aborts loudly with its location.
// Bad user input never reaches these; it throws a flatflight::Error (see errors.h) instead.

#include <cstdio>
#include <cstdlib>

#define FF_DEMAND(cond)                                                                    \
  do {                                                                                     \
    if (!(cond)) {                                                                         \
      std::fprintf(stderr, "flatflight: internal assumption failed: %s at %s:%d\n", #cond, \
                   __FILE__, __LINE__);                                                    \
      std::abort();                                                                        \
    }                                                                                      \
  } while (false)
