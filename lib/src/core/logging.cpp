// riembez/core/logging.hpp: glog's minimum level, set once.
#include "riembez/core/logging.hpp"

#include <cstdlib>

#include <glog/logging.h>

namespace riembez {

void quiet_solver_logging() {
  // FATAL stays: a failed CHECK inside Ceres aborts, and its message is the
  // only trace of why.
  if (std::getenv("GLOG_minloglevel") == nullptr) FLAGS_minloglevel = google::GLOG_FATAL;
}

}  // namespace riembez
