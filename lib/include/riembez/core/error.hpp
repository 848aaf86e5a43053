#pragma once
// Typed errors of riembez. Every failure the library can detect is one of
// these; none is ever reported as a NaN or a silently wrong result.
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace riembez {

/// Base of every riembez error.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad user input (data file, config, option). The CLI maps it to exit code 2.
class InputError : public Error {
 public:
  InputError(const std::string& where, const std::string& what)
      : Error(where.empty() ? what : where + ": " + what), where_(where), what_(what) {}
  const std::string& where() const { return where_; }
  const std::string& problem() const { return what_; }

 private:
  std::string where_, what_;
};

/// The logarithm Log_A(B) is not unique: A^T B has an eigenvalue -1
/// (rotation angle pi), i.e. B lies on the cut locus of A. ERRATA item 14.
/// Carries both points so that the caller can name them.
class CutLocusError : public Error {
 public:
  CutLocusError(const std::string& msg, Eigen::MatrixXd a, Eigen::MatrixXd b)
      : Error(msg), a_(std::move(a)), b_(std::move(b)) {}
  const Eigen::MatrixXd& a() const { return a_; }
  const Eigen::MatrixXd& b() const { return b_; }

 private:
  Eigen::MatrixXd a_, b_;
};

/// A point that is not on the manifold (not orthogonal, det -1, NaN...).
class InvalidPointError : public Error {
 public:
  using Error::Error;
};

/// A method was asked something it cannot do (wrong manifold, too few points).
class MethodError : public Error {
 public:
  using Error::Error;
};

/// A curve was evaluated at a time outside its span [t_begin, t_end] (the
/// `error` extrapolation policy, and every curve's own range check).
class OutOfRangeError : public MethodError {
 public:
  OutOfRangeError(double t, double t_begin, double t_end, const std::string& who = "");
  double t() const { return t_; }
  double t_begin() const { return t_begin_; }
  double t_end() const { return t_end_; }

 private:
  double t_, t_begin_, t_end_;
};

}  // namespace riembez
