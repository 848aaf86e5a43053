#pragma once
// The one runtime manifold interface (STYLE lesson 1). Curves, methods and
// metrics are written against it only. It names capabilities, not types:
// what the methods and metrics need of a Riemannian symmetric space. A new
// manifold is one scalar-generic class in one file (see sphere.hpp for a
// short example) plus one entry in the type list of geometries.hpp;
// ManifoldModel<Geo> (manifold_model.hpp) turns it into a Manifold.
//
// Axioms every implementation satisfies (tests/test_manifold_contract.cpp
// checks them, one line per manifold):
//  - exp(p, log(p, q)) == q and log(p, exp(p, v)) == v for |v| below the
//    injectivity radius;
//  - distance(p, q) == norm(p, log(p, q)) == distance(q, p);
//  - geodesic(p, q, 0) == p, geodesic(p, q, 1) == q, constant speed;
//  - symmetry(p, .) is an involutive isometry fixing p and reversing
//    geodesics through p: symmetry(p, exp(p, v)) == exp(p, -v);
//  - dsymmetry(p, q, .) is its differential at q (maps T_q to T_{s_p(q)});
//  - transport(p, q, .) is the parallel transport along the minimising
//    geodesic from p to q: an isometry T_p -> T_q that carries log(p, q) to
//    -log(q, p);
//  - to_coordinates / from_coordinates are inverse isometries between T_p
//    and R^dim;
//  - log throws CutLocusError (never returns a wrong vector) when q is on
//    the cut locus of p.
//
// Points and tangent vectors are ambient matrices (rows() x cols()):
// SO(n) and SPD(n) n x n, Gr(n,k) an n x k orthonormal basis of the plane
// (any basis names the same point; tangent vectors are horizontal lifts at
// that basis), R^m, S^d and H^d column vectors. The Taylor2 overloads give
// exact first and second derivatives along one parameter; the curves use
// them.
#include <memory>
#include <string>
#include <vector>
#include <utility>

#include "riembez/core/random.hpp"
#include "riembez/core/taylor2.hpp"
#include "riembez/geometry/matrix_functions.hpp"

namespace riembez {

template <template <typename> class Geo>
class ManifoldModel;

class Manifold {
 public:
  virtual ~Manifold() = default;

  /// The canonical spec: "SO(3)", "R^2", "S^2", "SPD(3)", "Gr(4,2)", "H^2".
  virtual std::string name() const = 0;
  virtual int dim() const = 0;   ///< intrinsic dimension
  virtual int rows() const = 0;  ///< shape of a point matrix
  virtual int cols() const = 0;

  /// The base point (SO(n): I; R^m: 0; S^d, H^d: e_0; SPD: I; Gr: [I_k; 0]).
  virtual Mat identity() const = 0;
  virtual Mat exp(const Mat& p, const Mat& v) const = 0;
  virtual Mat log(const Mat& p, const Mat& q) const = 0;
  virtual Mat geodesic(const Mat& p, const Mat& q, double t) const = 0;
  virtual double inner(const Mat& p, const Mat& u, const Mat& v) const = 0;
  virtual double distance(const Mat& p, const Mat& q) const = 0;
  /// The geodesic symmetry s_p and its differential at q.
  virtual Mat symmetry(const Mat& p, const Mat& q) const = 0;
  virtual Mat dsymmetry(const Mat& p, const Mat& q, const Mat& v) const = 0;
  /// Parallel transport of v in T_p along the minimising geodesic to q.
  virtual Mat transport(const Mat& p, const Mat& q, const Mat& v) const = 0;
  /// Orthogonal projection of an ambient matrix onto T_p.
  virtual Mat project_tangent(const Mat& p, const Mat& x) const = 0;
  /// Coordinates of v in T_p in an orthonormal basis of T_p (in the metric
  /// at p), and back. The basis depends only on p.
  virtual Eigen::VectorXd to_coordinates(const Mat& p, const Mat& v) const = 0;
  virtual Mat from_coordinates(const Mat& p, const Eigen::VectorXd& c) const = 0;
  /// The covariant (Levi-Civita) acceleration D_t gamma' at gamma(t) = p of a
  /// curve with ambient velocity v = gamma'(t) and ambient second derivative
  /// a = gamma''(t).
  virtual Mat covariant_acceleration(const Mat& p, const Mat& v, const Mat& a) const = 0;
  /// Infinity for Hadamard spaces (R^m, SPD(n), H^d).
  virtual double injectivity_radius() const = 0;
  /// How far v in T_p reaches towards the boundary of the domain where
  /// Exp_p is injective: below 1 inside, 1 on the cut locus (SO(n): the
  /// largest rotation angle of p^T v over pi; S^d: |v|/pi; Gr(n,k): the
  /// largest principal angle over pi/2; 0 on Hadamard spaces).
  virtual double injectivity_fraction(const Mat& p, const Mat& v) const = 0;

  /// The nearest point of the manifold to an ambient matrix.
  virtual Mat project_point(const Mat& x) const = 0;
  /// "" if p is a valid point to `tol`, else a reason ("not orthogonal:
  /// |R^T R - I| = 3e-5", "not a unit vector: ...", "not finite").
  virtual std::string check_point(const Mat& p, double tol) const = 0;
  /// A random point (Haar for SO(n), uniform for S^d and Gr, a Gaussian
  /// tangent vector at the base point mapped by exp for SPD and H^d).
  virtual Mat random_point(Rng& rng) const = 0;
  /// A random tangent vector at p with unit norm and uniform direction.
  virtual Mat random_unit_tangent(const Mat& p, Rng& rng) const = 0;

  /// The optional Lie-group capability (SO(n), R^m): left trivialisation to
  /// the algebra (SO(n): p^T v; R^m: v) and back. Used where the paper
  /// combines vectors that live at different points (ERRATA item 12).
  /// Throws MethodError on spaces without it.
  virtual bool is_lie_group() const = 0;
  virtual Mat to_algebra(const Mat& p, const Mat& v) const = 0;
  virtual Mat from_algebra(const Mat& p, const Mat& xi) const = 0;

  virtual MatT2 exp(const MatT2& p, const MatT2& v) const = 0;
  virtual MatT2 log(const MatT2& p, const MatT2& q) const = 0;
  virtual MatT2 geodesic(const MatT2& p, const MatT2& q, const Taylor2& t) const = 0;

  double norm(const Mat& p, const Mat& v) const { return std::sqrt(inner(p, v, v)); }
  /// norm(p_k, v_k) for m points and vectors stored flat (rows() * cols()
  /// doubles each, column-major): the metrics' inner loop, without a matrix
  /// per point where the metric is the ambient (Frobenius) one.
  virtual void norms(const double* points, const double* vectors, std::size_t m, double* out) const = 0;

  /// The geometry class behind this manifold if it is exactly Geo, else
  /// nullptr. Fast paths (the SO(3) kernels, closed-form Jacobians) check
  /// the exact type this way; nothing infers a type from a property.
  template <template <typename> class Geo>
  const Geo<double>* as() const;
  template <template <typename> class Geo>
  bool is() const {
    return as<Geo>() != nullptr;
  }
};

using ManifoldPtr = std::shared_ptr<const Manifold>;

/// The coordinate maps at p as matrices on the column-major ambient vector:
/// B (ambient x dim), column k = from_coordinates(p, e_k), and C (dim x
/// ambient), column a = to_coordinates(p, project_tangent(p, e_a)). C B = I,
/// and C is the left inverse that vanishes on the normal space: the
/// Jacobian of "ambient perturbation -> tangent coordinates".
struct TangentFrame {
  Mat B;
  Mat C;
};
TangentFrame tangent_frame(const Manifold& M, const Mat& p);

/// From a spec: "SO(3)", "R^2", "S^2", "SPD(3)", "Gr(4,2)", "H^2" (spaces,
/// case and the punctuation are not significant: "so3", "r2" work too).
/// Throws InputError naming the spec and the known forms.
ManifoldPtr make_manifold(const std::string& spec);
/// The spec forms of every geometry of the type list ("SO(n)", "S^d", ...).
std::vector<std::string> manifold_spec_forms();
/// For every form, the specs of its small valid sizes (1..5; Gr(n,k) with
/// k < n <= 5): what `riembez methods` probes to say where a method runs.
std::vector<std::pair<std::string, std::vector<std::string>>> manifold_probe_specs();
/// SO(n), n >= 2, and R^m, m >= 1 (shorthands for make_manifold).
ManifoldPtr make_special_orthogonal(int n);
ManifoldPtr make_euclidean(int m);

}  // namespace riembez
