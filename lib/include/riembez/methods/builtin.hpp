#pragma once
// Factories of the built-in methods (registered in lib/src/methods/registry.cpp).
#include <memory>

#include "riembez/methods/method.hpp"

namespace riembez {

std::unique_ptr<Method> make_sa_c1();          // paper Algorithm 1 (sa_c1.cpp)
std::unique_ptr<Method> make_sa_c2_printed();  // paper Algorithm 2 as printed (sa_c2.cpp)
std::unique_ptr<Method> make_sa_c2();          // paper Algorithm 2 corrected, ERRATA 11 (sa_c2.cpp)

}  // namespace riembez
