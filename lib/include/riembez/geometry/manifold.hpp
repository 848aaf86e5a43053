#pragma once
// The one runtime manifold interface (STYLE lesson 1). Curves, methods and
// metrics are written against it only, so a new manifold is one file: a
// scalar-generic class with the members of SpecialOrthogonal<S> (see
// special_orthogonal.hpp), wrapped by ManifoldModel<Geo>, plus a line in
// make_manifold().
//
// Axioms every implementation satisfies (tests/test_manifold.cpp checks them
// over SO(2..6) and R^m):
//  - exp(p, log(p, q)) == q and log(p, exp(p, v)) == v for |v| below the
//    injectivity radius;
//  - distance(p, q) == norm(p, log(p, q)) == distance(q, p);
//  - geodesic(p, q, 0) == p, geodesic(p, q, 1) == q, constant speed;
//  - symmetry(p, .) is an involutive isometry fixing p and reversing
//    geodesics through p: symmetry(p, exp(p, v)) == exp(p, -v);
//  - dsymmetry(p, q, .) is its differential at q (maps T_q to T_{s_p(q)}).
//  - log throws CutLocusError (never returns a wrong vector) when q is on
//    the cut locus of p.
//
// Tangent vectors are ambient matrices of the same shape as points (for
// SO(n): H = R Omega). The Taylor2 overloads give exact first and second
// derivatives along one parameter; the curves use them.
#include <memory>
#include <string>

#include "riembez/core/random.hpp"
#include "riembez/core/taylor2.hpp"
#include "riembez/geometry/so_n.hpp"

namespace riembez {

class Manifold {
 public:
  virtual ~Manifold() = default;

  virtual std::string name() const = 0;  ///< "SO(3)", "R^2"
  virtual int dim() const = 0;           ///< intrinsic dimension
  virtual int rows() const = 0;          ///< shape of a point matrix
  virtual int cols() const = 0;
  virtual bool is_flat() const = 0;
  /// For SO(n) the n, for R^m the m.
  virtual int size_parameter() const = 0;
  virtual bool is_special_orthogonal() const = 0;

  virtual Mat identity() const = 0;
  virtual Mat exp(const Mat& p, const Mat& v) const = 0;
  virtual Mat log(const Mat& p, const Mat& q) const = 0;
  virtual Mat geodesic(const Mat& p, const Mat& q, double t) const = 0;
  virtual double inner(const Mat& p, const Mat& u, const Mat& v) const = 0;
  virtual double distance(const Mat& p, const Mat& q) const = 0;
  virtual Mat symmetry(const Mat& p, const Mat& q) const = 0;
  virtual Mat dsymmetry(const Mat& p, const Mat& q, const Mat& v) const = 0;
  virtual Mat project_tangent(const Mat& p, const Mat& x) const = 0;
  /// Left trivialisation to the tangent space at the identity (SO(n): p^T v;
  /// R^m: v) and back. Used where the paper combines vectors that live at
  /// different points (ERRATA item 12).
  virtual Mat to_algebra(const Mat& p, const Mat& v) const = 0;
  virtual Mat from_algebra(const Mat& p, const Mat& xi) const = 0;

  /// The nearest point of the manifold to an ambient matrix (SO(n): the
  /// orthogonal polar factor, with det fixed to +1).
  virtual Mat project_point(const Mat& x) const = 0;
  /// "" if p is a valid point to `tol`, else a reason ("not orthogonal:
  /// |R^T R - I| = 3e-5", "det = -1", "not finite").
  virtual std::string check_point(const Mat& p, double tol) const = 0;
  /// A random point: Haar-distributed for SO(n), standard normal for R^m.
  virtual Mat random_point(Rng& rng) const = 0;
  /// A random tangent vector at p with unit norm and uniform direction.
  virtual Mat random_unit_tangent(const Mat& p, Rng& rng) const = 0;

  virtual MatT2 exp(const MatT2& p, const MatT2& v) const = 0;
  virtual MatT2 log(const MatT2& p, const MatT2& q) const = 0;
  virtual MatT2 geodesic(const MatT2& p, const MatT2& q, const Taylor2& t) const = 0;

  double norm(const Mat& p, const Mat& v) const { return std::sqrt(inner(p, v, v)); }
};

using ManifoldPtr = std::shared_ptr<const Manifold>;

/// SO(n), n >= 2.
ManifoldPtr make_special_orthogonal(int n);
/// R^m, m >= 1.
ManifoldPtr make_euclidean(int m);
/// From a name: "SO(3)", "so3", "SO3", "R^2", "R2". Throws InputError.
ManifoldPtr make_manifold(const std::string& spec);

}  // namespace riembez
