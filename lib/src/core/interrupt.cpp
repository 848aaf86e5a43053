// Cooperative interruption (riembez/core/interrupt.hpp): one hook per
// thread, the innermost scope's.
#include "riembez/core/interrupt.hpp"

namespace riembez {
namespace {
thread_local ScopedInterruptHook* t_current = nullptr;
}  // namespace

ScopedInterruptHook::ScopedInterruptHook(InterruptHook hook, void* context)
    : hook_(hook), context_(context), previous_(t_current) {
  t_current = this;
}

ScopedInterruptHook::~ScopedInterruptHook() { t_current = previous_; }

bool interrupt_requested() noexcept {
  ScopedInterruptHook* h = t_current;
  if (!h) return false;
  if (!h->stopped_ && h->hook_ && h->hook_(h->context_)) h->stopped_ = true;
  return h->stopped_;
}

void interruption_point() {
  if (interrupt_requested()) throw Interrupted();
}

}  // namespace riembez
