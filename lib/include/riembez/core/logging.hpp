#pragma once
// Logging of the libraries riembez calls.

namespace riembez {

/// Ceres logs through glog, and some of its messages are not governed by
/// Solver::Options::logging_type = SILENT: when a cost evaluation fails (a
/// cut locus, a non-finite cost) it prints "WARNING: Logging before
/// InitGoogleLogging()" and "E... Terminating: Residual and Jacobian
/// evaluation failed." to standard error, though riembez reports that
/// failure in the method's status and notes. The command-line program and
/// the Python module call this once at start, so that those lines do not
/// mix with their own output; a program that links the library keeps its
/// own glog settings unless it calls this. A GLOG_minloglevel set in the
/// environment wins (glog reads it as the flag's default), so the messages
/// can still be seen: GLOG_minloglevel=0 riembez ...
void quiet_solver_logging();

}  // namespace riembez
