#include "riembez/methods/paper_composite.hpp"

#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "riembez/core/error.hpp"
#include "riembez/methods/flat_paper.hpp"

namespace riembez::paper {

double c1_tie_coefficient(int j, int N) {
  // Degree 2 against 3 at knot 1: 2 Log(Z1-) = -3 Log(Z1+), so -2/3;
  // degree 3 against 2 at knot N-1: -3/2; cubic against cubic: -1.
  // For N = 2 (not used by the paper) both ends are quadratic: -1.
  if (N == 2) return -1.0;
  if (j == 1) return -2.0 / 3.0;
  if (j == N - 1) return -1.5;
  return -1.0;
}

Mat c1_plus(const Manifold& M, const Mat& Rj, const Mat& Zminus_j, int j, int N) {
  const double c = c1_tie_coefficient(j, N);
  if (c == -1.0) return M.symmetry(Rj, Zminus_j);  // exact geodesic symmetry
  return M.exp(Rj, M.log(Rj, Zminus_j) * c);
}

std::vector<Mat> c1_plus_from_minus(const Manifold& M, const std::vector<Mat>& R, const std::vector<Mat>& Zminus) {
  const int N = static_cast<int>(R.size()) - 1;
  std::vector<Mat> Zplus;
  Zplus.reserve(Zminus.size());
  for (int j = 1; j <= N - 1; ++j) Zplus.push_back(c1_plus(M, R[j], Zminus[j - 1], j, N));
  return Zplus;
}

std::vector<std::vector<Mat>> composite_segments(const std::vector<Mat>& R, const std::vector<Mat>& Zminus,
                                                 const std::vector<Mat>& Zplus) {
  const int N = static_cast<int>(R.size()) - 1;
  std::vector<std::vector<Mat>> seg;
  seg.push_back({R[0], Zminus[0], R[1]});
  for (int i = 2; i <= N - 1; ++i) seg.push_back({R[i - 1], Zplus[i - 2], Zminus[i - 1], R[i]});
  seg.push_back({R[N - 1], Zplus[N - 2], R[N]});
  return seg;
}

void fill_solution(Solution& solution, const InterpolationProblem& problem, const std::vector<Mat>& R,
                   const std::vector<Mat>& Zminus, const std::vector<Mat>& Zplus) {
  solution.curve = std::make_shared<BezierSpline>(problem.manifold, problem.t0, problem.dt,
                                                  composite_segments(R, Zminus, Zplus));
  solution.control_points.clear();
  for (std::size_t j = 0; j < Zminus.size(); ++j) {
    solution.control_points.emplace_back("Z" + std::to_string(j + 1) + "-", Zminus[j]);
    solution.control_points.emplace_back("Z" + std::to_string(j + 1) + "+", Zplus[j]);
  }
}

Eigen::RowVectorXd flatten(const Mat& m) {
  return Eigen::Map<const Eigen::RowVectorXd>(m.data(), m.size());
}

Mat unflatten(const Eigen::RowVectorXd& v, int rows, int cols) {
  return Eigen::Map<const Mat>(v.data(), rows, cols);
}

Mat data_log_algebra(const Manifold& M, const std::vector<Mat>& R, int i, int k, const std::string& who) {
  try {
    return M.to_algebra(R[i], M.log(R[i], R[k]));
  } catch (const CutLocusError& e) {
    std::ostringstream os;
    os << who << ": data points " << i << " and " << k
       << " are on each other's cut locus, so Log_{R_" << i << "}(R_" << k
       << ") is not unique (Theorem 1 needs every R_i^T R_k close to I): " << e.what();
    throw CutLocusError(os.str(), R[i], R[k]);
  }
}

Mat algorithm1_control(const Manifold& M, const std::vector<Mat>& R, int i) {
  const int N = static_cast<int>(R.size()) - 1;
  const Eigen::VectorXd w = flat::msa_weights_row(N, i);
  Mat y = Mat::Zero(R[i].rows(), R[i].cols());
  for (int k = 0; k <= N; ++k) {
    if (k == i || w(k) == 0.0) continue;  // Log_{R_i}(R_i) = 0
    y += w(k) * data_log_algebra(M, R, i, k, "Algorithm 1");
  }
  return M.exp(R[i], M.from_algebra(R[i], y));
}

std::pair<Mat, Mat> algorithm2_knot_vectors(const Manifold& M, const Mat& Ri, const Mat& a, const Mat& b, int i,
                                            const std::string& who) {
  try {
    const Mat vel_end = -M.log(b, a);  // alpha'(1, a, b), a vector at b
    const Mat W = M.symmetry(Ri, b);
    const Mat v1 = M.to_algebra(W, M.dsymmetry(Ri, b, vel_end));
    const Mat v2 = M.to_algebra(b, M.log(b, Ri));
    return std::make_pair(v1, v2);
  } catch (const CutLocusError& e) {
    std::ostringstream os;
    os << who << ": the recursion reached the cut locus at knot " << i
       << " (its control points have drifted a distance pi apart; see ERRATA 6 and 12): " << e.what();
    throw CutLocusError(os.str(), e.a(), e.b());
  }
}

double algebra_angle(const Manifold& M, const Mat& xi) {
  if (!M.is_special_orthogonal()) return 0.0;
  if (xi.rows() == 2) return std::abs(xi(1, 0));
  if (xi.rows() == 3) return std::sqrt(xi(2, 1) * xi(2, 1) + xi(0, 2) * xi(0, 2) + xi(1, 0) * xi(1, 0));
  Eigen::SelfAdjointEigenSolver<Mat> es(Mat(xi.transpose() * xi), Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
}

Algorithm2Controls algorithm2_forward(const Manifold& M, const std::vector<Mat>& R, const Mat& Z1minus, bool printed,
                                      bool lifted_end, const std::string& who, bool check_injectivity) {
  const int N = static_cast<int>(R.size()) - 1;
  // With check_injectivity, refuse a vector the curve's geodesics would not
  // reproduce (angle >= pi); `what` names it in the error.
  auto checked = [&](const Mat& xi, const Mat& base, int knot, const char* what) {
    if (check_injectivity && !(algebra_angle(M, xi) < so::kPi - so::kCutLocusAngleTol)) {
      std::ostringstream os;
      os << who << ": the recursion left the injectivity radius at knot " << knot << ": " << what
         << " has rotation angle " << algebra_angle(M, xi) << " >= pi (ERRATA 6, 12)";
      throw CutLocusError(os.str(), base, M.exp(base, M.from_algebra(base, xi)));
    }
    return xi;
  };
  auto tie = [&](int j, const Mat& zminus) {
    if (check_injectivity && c1_tie_coefficient(j, N) != -1.0)
      checked(Mat(M.to_algebra(R[j], M.log(R[j], zminus)) * c1_tie_coefficient(j, N)), R[j], j, "the C1 tie");
    return c1_plus(M, R[j], zminus, j, N);
  };
  Algorithm2Controls out;
  std::vector<Mat>& Zminus = out.Zminus;
  std::vector<Mat>& Zplus = out.Zplus;
  Zminus.resize(N - 1);
  Zplus.resize(N - 1);
  Zminus[0] = Z1minus;
  Zplus[0] = tie(1, Zminus[0]);
  {
    const auto [v1, v2] = algorithm2_knot_vectors(M, R[1], R[0], Zminus[0], 1, who);
    const Mat xi = printed ? Mat((v1 - 4.0 * v2) / 3.0) : Mat(v1 / 3.0 + v2);  // line 6
    Zminus[1] = M.exp(Zplus[0], M.from_algebra(Zplus[0], checked(xi, Zplus[0], 1, "the step")));
  }
  for (int i = 2; i <= N - 2; ++i) {
    Zplus[i - 1] = tie(i, Zminus[i - 1]);  // line 8
    const auto [v1, v2] = algorithm2_knot_vectors(M, R[i], Zplus[i - 2], Zminus[i - 1], i, who);
    const Mat xi = printed ? Mat(v1 - 2.0 * v2) : Mat(v1 + 2.0 * v2);  // line 9
    Zminus[i] = M.exp(Zplus[i - 1], M.from_algebra(Zplus[i - 1], checked(xi, Zplus[i - 1], i, "the step")));
  }
  Zplus[N - 2] = tie(N - 1, Zminus[N - 2]);  // line 12, -3/2
  if (lifted_end) {
    const auto [v1, v2] = algorithm2_knot_vectors(M, R[N - 1], Zplus[N - 3], Zminus[N - 2], N - 1, who);
    const Mat xi = checked(Mat(3.0 * v1 + 4.5 * v2), Zplus[N - 2], N - 1, "the lifted (15c)");
    out.moved_end = M.project_point(M.exp(Zplus[N - 2], M.from_algebra(Zplus[N - 2], xi)));
  }
  return out;
}

}  // namespace riembez::paper
