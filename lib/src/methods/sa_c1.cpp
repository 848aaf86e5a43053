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
#include "riembez/core/error.hpp"
#include "riembez/methods/builtin.hpp"
#include "riembez/methods/paper_composite.hpp"

namespace riembez {
namespace {

class SaC1 : public Method {
 public:
  std::string name() const override { return "sa-c1"; }
  std::string description() const override {
    return "paper Algorithm 1: Euclidean MSA in every tangent space T_{R_i}, C1 composite Bezier (quadratic ends, "
           "cubic inside)";
  }
  int min_N() const override { return 3; }

 protected:
  Solution build(const InterpolationProblem& p) const override {
    const Manifold& M = *p.manifold;
    const int N = p.N();
    std::vector<Mat> Zminus;
    for (int i = 1; i <= N - 1; ++i) Zminus.push_back(paper::algorithm1_control(M, p.points, i));
    const std::vector<Mat> Zplus = paper::c1_plus_from_minus(M, p.points, Zminus);
    Solution s;
    paper::fill_solution(s, p, p.points, Zminus, Zplus);
    return s;
  }
};

}  // namespace

std::unique_ptr<Method> make_sa_c1() { return std::make_unique<SaC1>(); }

}  // namespace riembez
