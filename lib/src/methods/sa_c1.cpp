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
#include "riembez/core/error.hpp"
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

 protected:
  Solution build(const InterpolationProblem& p) const override {
    const Manifold& M = *p.manifold;
    const int N = p.N();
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
  bool local_;
};

}  // namespace

std::unique_ptr<Method> make_sa_c1() { return std::make_unique<SaC1>(false); }
std::unique_ptr<Method> make_sa_c1_local() { return std::make_unique<SaC1>(true); }

}  // namespace riembez
