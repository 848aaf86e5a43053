#pragma once
// Cooperative interruption of long computations.
//
// A front end that can be interrupted installs a hook on the thread that
// computes: the Python bindings (Ctrl-C: KeyboardInterrupt), and the sweep's
// workers (a sweep told to stop). The library's long loops ask
// interrupt_requested() or call interruption_point() between steps; the
// latter throws Interrupted when the hook says stop. Nothing is asked, and
// nothing changes, on a thread without a hook (the CLI, plain C++ callers):
// one thread-local pointer is read.
//
// Where the library asks (the granularity of an interruption):
//   - Method::solve, before a method builds;
//   - every Ceres iteration (msa-ceres, riemannian-cubic): the solve is
//     aborted through its iteration callback, then Interrupted thrown;
//   - every Newton step or fixed-point sweep of sa-c2-exact, and every
//     tangent space of its sa-c1 start;
//   - every solve of rotation-spline's fixed point;
//   - a sweep, between the methods of a cell and between cells.
// The direct methods (sa-c2, sa-c2-printed, popiel-noakes, shoemake, squad,
// sa-c1-local) are single O(N) passes and run to their end, as do one
// method's metrics and sa-c2-shoot's NLopt runs.
//
// An interrupted computation leaves nothing behind: Interrupted is not a
// method failure, no Solution is returned, and a sweep writes no row for
// the cell it was computing.
#include <string>

#include "riembez/core/error.hpp"

namespace riembez {

/// Thrown by interruption_point() when this thread's hook asked to stop.
class Interrupted : public Error {
 public:
  Interrupted() : Error("interrupted") {}
};

/// Asked by interrupt_requested(): true to stop. Called on the thread that
/// installed it, as often as the loops ask (it should be cheap, or keep its
/// own time budget). It must not throw.
using InterruptHook = bool (*)(void* context);

/// Installs a hook on this thread for the scope (the previous one is
/// restored after). Once the hook has said stop, interrupt_requested() stays
/// true in the scope without asking it again.
class ScopedInterruptHook {
 public:
  ScopedInterruptHook(InterruptHook hook, void* context);
  ~ScopedInterruptHook();
  ScopedInterruptHook(const ScopedInterruptHook&) = delete;
  ScopedInterruptHook& operator=(const ScopedInterruptHook&) = delete;

 private:
  friend bool interrupt_requested() noexcept;
  InterruptHook hook_;
  void* context_;
  bool stopped_ = false;
  ScopedInterruptHook* previous_;
};

/// True when this thread's hook says stop (false without a hook). Never throws.
bool interrupt_requested() noexcept;

/// Throws Interrupted when interrupt_requested().
void interruption_point();

}  // namespace riembez
