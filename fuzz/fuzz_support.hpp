#pragma once
// What every harness shares: the contract's failure report. A harness that
// sees a broken contract (an untyped exception, a NaN in an `ok` result)
// prints why and aborts, which libFuzzer records as a crash with its input.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "riembez/core/error.hpp"

namespace riembez::fuzz {

[[noreturn]] inline void contract_broken(const std::string& what) {
  std::fprintf(stderr, "riembez fuzz: contract broken: %s\n", what.c_str());
  std::abort();
}

inline void require(bool ok, const std::string& what) {
  if (!ok) contract_broken(what);
}

}  // namespace riembez::fuzz
