// Programmer-error checks: abort with file/line. Expected outcomes never go through here.
#pragma once

#include <cstdio>
#include <cstdlib>

#define SAFEVLN_CHECK(cond)                                                          \
  do {                                                                               \
    if (!(cond)) {                                                                   \
      std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                  \
    }                                                                                \
  } while (0)
