// The built-in methods: one line per method (DESIGN.md method names).
#include "riembez/methods/builtin.hpp"
#include "riembez/methods/method.hpp"

namespace riembez {

const MethodRegistry& MethodRegistry::builtin() {
  static const MethodRegistry registry = [] {
    MethodRegistry r;
    r.add(make_sa_c1());
    r.add(make_sa_c2_printed());
    r.add(make_sa_c2());
    return r;
  }();
  return registry;
}

}  // namespace riembez
