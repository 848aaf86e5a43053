// sa-c1: the paper's Algorithm 1, the C1 composite Bezier on SO(n).
//
// ERRATA 10: the loop over k closes before step 5 (the Euclidean solve
// needs all N+1 mapped points at once); only row i of X_i is used for Z_i^-.
// Because only that row is needed, each tangent space i costs one O(N)
// banded solve (flat::msa_weights_row) instead of a dense inverse, and the
// points are never moved (Algorithm 1's R-tilde only matters for the C2
// construction of Algorithm 2). The cost is still O(N^2) matrix logs: every
// point is mapped into every tangent space, which is also what breaks the
// method once some pair of data points is far apart (Theorem 1's
// "sufficiently close" hypothesis): a CutLocusError names the pair.
//
// sa-c1-local (issue 6): the same curve, with each tangent-space sum
// restricted to the data points whose weight is not negligible
// (flat::msa_weights_window): O(N) logs in all, and far points never enter
// a tangent space, so it stays defined where sa-c1 meets the cut locus. All
// knots are built in one pass (paper::algorithm1_controls_local), which on
// SO(3) computes each pair's log once.
//
// Ends: the paper's quadratic end segments by default; sa-c1 also takes
// natural ends (every segment cubic, free end velocities). In flat space the
// minimiser of int |gamma''|^2 dt over the C1 piecewise cubics through the
// data with free ends is the natural cubic spline, so Algorithm 1's solve in
// T_{R_i} becomes the natural spline's velocity at knot i there.
#include <memory>
#include <sstream>

#include "riembez/core/error.hpp"
#include "riembez/curves/bezier.hpp"
#include "riembez/methods/builtin.hpp"
#include "riembez/methods/flat_paper.hpp"
#include "riembez/methods/paper_composite.hpp"

namespace riembez {
namespace {

class SaC1 : public Method {
 public:
  explicit SaC1(bool local) : local_(local) {}
  std::string name() const override { return local_ ? "sa-c1-local" : "sa-c1"; }
  std::string description() const override {
    return local_ ? "sa-c1 with each tangent-space solve restricted to the 2h+3 nearest data points (option window = "
                    "h, default 32: the neglected MSA weights decay like (2-sqrt 3)^|i-k| and are below 1e-17); "
                    "O(N), equal to sa-c1 to round-off, defined where far points are past the cut locus"
                  : "paper Algorithm 1: Euclidean MSA in every tangent space T_{R_i}, C1 composite Bezier (quadratic "
                    "ends, cubic inside)";
  }
  int min_N() const override { return 3; }
  std::vector<std::string> option_keys() const override {
    return local_ ? std::vector<std::string>{"window"} : std::vector<std::string>{};
  }
  bool nonuniform_times() const override { return true; }
  std::vector<EndKind> end_conditions() const override {
    return local_ ? std::vector<EndKind>{} : std::vector<EndKind>{EndKind::Paper, EndKind::Natural};
  }

 protected:
  Solution build(const InterpolationProblem& p) const override {
    const Manifold& M = *p.manifold;
    const int N = p.N();
    if (p.ends.kind == EndKind::Natural) return build_natural(p);
    int h = 0;
    if (local_) {
      h = p.options.get_int("window", flat::kMsaWindowHalfWidth);
      if (h < 1) throw InputError("option 'window'", "the half width must be >= 1, got " + std::to_string(h));
    }
    const std::vector<double> steps = p.nonuniform_steps();
    std::vector<Mat> Zminus;
    paper::FarPairs far;
    if (local_) {
      Zminus = paper::algorithm1_controls_local(M, p.points, h, &far, steps);
    } else {
      for (int i = 1; i <= N - 1; ++i) Zminus.push_back(paper::algorithm1_control(M, p.points, i, &far, steps));
    }
    std::vector<Mat> Zplus = paper::c1_plus_from_minus(M, p.points, Zminus, steps);
    const std::string wrapped = paper::wrapped_tie_note(paper::wrapped_tie(M, p.points, Zminus, steps));
    Solution s;
    if (!wrapped.empty()) s.notes.push_back(wrapped);
    paper::fill_solution(s, p, p.points, std::move(Zminus), std::move(Zplus));
    // The curve is still returned and measured: the broken hypothesis is
    // what the row shows, next to what it did to the metrics.
    const std::string note = far.note(N - 1);
    if (!note.empty()) s.notes.push_back(note);
    return s;
  }

 private:
  /// Natural ends: every segment cubic, (R_s, Z_s^+, Z_{s+1}^-, R_{s+1}),
  /// with Z_i^+ = Exp_{R_i}(h_i v_i / 3) and Z_i^- = Exp_{R_i}(-h_{i-1} v_i / 3)
  /// from one velocity v_i per knot, Algorithm 1's solve in T_{R_i} with
  /// the natural spline's weights (paper::algorithm1_natural_velocity). C1
  /// by construction; on flat spaces the natural cubic spline.
  Solution build_natural(const InterpolationProblem& p) const {
    const Manifold& M = *p.manifold;
    const int N = p.N();
    std::vector<double> steps = p.nonuniform_steps();
    if (steps.empty()) steps.assign(static_cast<std::size_t>(N), p.dt);
    paper::FarPairs far;
    std::vector<Mat> plus(static_cast<std::size_t>(N)), minus(static_cast<std::size_t>(N) + 1);
    std::vector<int> wrapped;
    for (int i = 0; i <= N; ++i) {
      const Mat v = paper::algorithm1_natural_velocity(M, p.points, i, steps, &far);
      const std::size_t k = static_cast<std::size_t>(i);
      bool wraps = false;
      if (i < N) {
        const Mat a = v * (steps[k] / 3.0);
        wraps = wraps || !(M.injectivity_fraction(p.points[k], a) < 1.0);
        plus[k] = M.exp(p.points[k], a);
      }
      if (i > 0) {
        const Mat b = v * (-steps[k - 1] / 3.0);
        wraps = wraps || !(M.injectivity_fraction(p.points[k], b) < 1.0);
        minus[k] = M.exp(p.points[k], b);
      }
      if (wraps) wrapped.push_back(i);
    }
    Solution s;
    std::vector<std::vector<Mat>> segments;
    for (int i = 0; i < N; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      s.control_points.emplace_back("Z" + std::to_string(i) + "+", plus[k]);
      s.control_points.emplace_back("Z" + std::to_string(i + 1) + "-", minus[k + 1]);
      segments.push_back({p.points[k], plus[k], minus[k + 1], p.points[k + 1]});
    }
    if (p.uniform_times())
      s.curve = std::make_shared<BezierSpline>(p.manifold, p.t0, p.dt, std::move(segments));
    else
      s.curve = std::make_shared<BezierSpline>(p.manifold, p.times, std::move(segments));
    s.notes.push_back("natural ends (every segment cubic): one velocity per knot from the natural spline's weights "
                      "in its tangent space");
    if (!wrapped.empty()) {
      std::ostringstream os;
      os << "a control leg at R_" << wrapped.front() << " (and " << wrapped.size() - 1
         << " other knots) reaches past the injectivity radius: the curve does not leave along it there (not C1)";
      s.notes.push_back(os.str());
    }
    const std::string note = far.note(N + 1);
    if (!note.empty()) s.notes.push_back(note);
    return s;
  }

  bool local_;
};

}  // namespace

std::unique_ptr<Method> make_sa_c1() { return std::make_unique<SaC1>(false); }
std::unique_ptr<Method> make_sa_c1_local() { return std::make_unique<SaC1>(true); }

}  // namespace riembez
