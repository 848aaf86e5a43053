#pragma once
// ManifoldModel<Geo>: a scalar-generic geometry class as a runtime Manifold,
// instantiated for double and Taylor2. What a geometry class provides (the
// members of Sphere<S> in sphere.hpp are the reference):
//   static constexpr const char* kFamily;  "S", "SO", "SPD", "Gr", "H", "R"
//   static constexpr bool kPowerSpec;      true: "S^d", false: "SPD(n)"
//   static constexpr int kSizeCount;       1 ("S^d") or 2 ("Gr(n,k)")
//   static constexpr bool kLieGroup;       has to_algebra / from_algebra
//   static std::string size_problem(const std::vector<int>&);  "" if valid
//   explicit Geo(const std::vector<int>& sizes); std::vector<int> sizes() const;
//   name, dim, rows, cols, identity, exp, log, geodesic, inner, distance,
//   symmetry, dsymmetry, transport, project_tangent, to_coordinates,
//   from_coordinates, covariant_acceleration, injectivity_radius (scalar-
//   generic where the curves need derivatives: exp, log, geodesic), and
//   project_point, check_point, random_point, random_unit_tangent (double).
// Optional: static constexpr bool kAmbientMetric = true where inner(p, u, v)
// is the Frobenius product of the ambient matrices at every p (norms() then
// needs no matrices).
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "riembez/core/error.hpp"
#include "riembez/geometry/manifold.hpp"

namespace riembez {

template <template <typename> class Geo>
class ManifoldModel final : public Manifold {
 public:
  explicit ManifoldModel(const std::vector<int>& sizes) : g_(sizes), gt_(sizes) {}
  const Geo<double>& geometry() const { return g_; }

  std::string name() const override { return g_.name(); }
  int dim() const override { return g_.dim(); }
  int rows() const override { return g_.rows(); }
  int cols() const override { return g_.cols(); }

  Mat identity() const override { return g_.identity(); }
  Mat exp(const Mat& p, const Mat& v) const override { return g_.exp(p, v); }
  Mat log(const Mat& p, const Mat& q) const override { return g_.log(p, q); }
  Mat geodesic(const Mat& p, const Mat& q, double t) const override { return g_.geodesic(p, q, t); }
  double inner(const Mat& p, const Mat& u, const Mat& v) const override { return g_.inner(p, u, v); }
  double distance(const Mat& p, const Mat& q) const override { return g_.distance(p, q); }
  Mat symmetry(const Mat& p, const Mat& q) const override { return g_.symmetry(p, q); }
  Mat dsymmetry(const Mat& p, const Mat& q, const Mat& v) const override { return g_.dsymmetry(p, q, v); }
  Mat transport(const Mat& p, const Mat& q, const Mat& v) const override { return g_.transport(p, q, v); }
  Mat project_tangent(const Mat& p, const Mat& x) const override { return g_.project_tangent(p, x); }
  Eigen::VectorXd to_coordinates(const Mat& p, const Mat& v) const override { return g_.to_coordinates(p, v); }
  Mat from_coordinates(const Mat& p, const Eigen::VectorXd& c) const override { return g_.from_coordinates(p, c); }
  Mat covariant_acceleration(const Mat& p, const Mat& v, const Mat& a) const override {
    return g_.covariant_acceleration(p, v, a);
  }
  void norms(const double* points, const double* vectors, std::size_t m, double* out) const override {
    const Eigen::Index r = g_.rows(), c = g_.cols();
    const std::size_t size = static_cast<std::size_t>(r * c);
    if constexpr (kAmbientMetric) {
      (void)points;
      for (std::size_t k = 0; k < m; ++k) {
        double s = 0.0;
        for (std::size_t e = 0; e < size; ++e) s += vectors[k * size + e] * vectors[k * size + e];
        out[k] = std::sqrt(s);
      }
    } else {
      for (std::size_t k = 0; k < m; ++k) {
        const Mat p = Eigen::Map<const Mat>(points + k * size, r, c);
        const Mat v = Eigen::Map<const Mat>(vectors + k * size, r, c);
        out[k] = std::sqrt(g_.inner(p, v, v));
      }
    }
  }
  double injectivity_radius() const override { return g_.injectivity_radius(); }
  double injectivity_fraction(const Mat& p, const Mat& v) const override { return g_.injectivity_fraction(p, v); }

  Mat project_point(const Mat& x) const override { return g_.project_point(x); }
  std::string check_point(const Mat& p, double tol) const override { return g_.check_point(p, tol); }
  Mat random_point(Rng& rng) const override { return g_.random_point(rng); }
  Mat random_unit_tangent(const Mat& p, Rng& rng) const override { return g_.random_unit_tangent(p, rng); }

  bool is_lie_group() const override { return Geo<double>::kLieGroup; }
  Mat to_algebra(const Mat& p, const Mat& v) const override {
    if constexpr (Geo<double>::kLieGroup) {
      return g_.to_algebra(p, v);
    } else {
      (void)p, (void)v;
      throw MethodError(name() + " is not a Lie group: no left trivialisation");
    }
  }
  Mat from_algebra(const Mat& p, const Mat& xi) const override {
    if constexpr (Geo<double>::kLieGroup) {
      return g_.from_algebra(p, xi);
    } else {
      (void)p, (void)xi;
      throw MethodError(name() + " is not a Lie group: no left trivialisation");
    }
  }

  MatT2 exp(const MatT2& p, const MatT2& v) const override { return gt_.exp(p, v); }
  MatT2 log(const MatT2& p, const MatT2& q) const override { return gt_.log(p, q); }
  MatT2 geodesic(const MatT2& p, const MatT2& q, const Taylor2& t) const override { return gt_.geodesic(p, q, t); }

 private:
  template <typename G, typename = void>
  struct AmbientMetric : std::false_type {};
  template <typename G>
  struct AmbientMetric<G, std::void_t<decltype(G::kAmbientMetric)>> : std::bool_constant<G::kAmbientMetric> {};
  static constexpr bool kAmbientMetric = AmbientMetric<Geo<double>>::value;
  Geo<double> g_;
  Geo<Taylor2> gt_;
};

template <template <typename> class Geo>
const Geo<double>* Manifold::as() const {
  const auto* m = dynamic_cast<const ManifoldModel<Geo>*>(this);
  return m ? &m->geometry() : nullptr;
}

}  // namespace riembez
