// Exact jets of geodesic de Casteljau segments on SO(n), 4 <= n <= 8
// (bezier_so_n.hpp).
//
// Representation. Every de Casteljau point P(u) is carried with its body
// velocity and acceleration: P(u + h) = P exp(h w1 + h^2/2 w2 + O(h^3)),
// w1, w2 skew. This is what the jet asks for: with c = P(u) the final point,
// c log(c^T P(u + h)) = c (h w1 + h^2/2 w2) + O(h^3), so velocity = c w1 dudt
// and acceleration = c w2 dudt^2 with no further log. The first level is
// b_j exp(u X_j), X_j = log(b_j^T b_{j+1}), with w1 = X_j, w2 = 0 exactly;
// the X_j and their real Schur forms are computed once per segment.
//
// One geodesic step G(u) = A exp(u L), L = log(A^T B), for points A, B with
// body jets (a1, a2), (b1, b2):
//  1. R0 = A^T B and its real Schur form R0 = Q exp(Theta) Q^T (Eigen's
//     RealSchur; R0 is normal, so the quasi-triangular factor is block
//     diagonal up to rounding: for a normal matrix the part above any
//     diagonal split has the same Frobenius norm as the part below, which
//     is rounding). Theta has 2 x 2 blocks [[0, -t], [t, 0]] (t from atan2
//     of the block, accurate at every angle) and zero 1 x 1 blocks; a block
//     within kCutLocusMargin of pi, or an eigenvalue -1, returns false.
//  2. In the basis Q, A^T B (u + h) = exp(Theta) exp(rho(h)) with
//     rho1 = b1 - Ad a1, rho2 = b2 - Ad a2 + [-Ad a1, b1] (second-order BCH,
//     Ad = conjugation by exp(-Theta), block-diagonal: O(n^2)).
//  3. The log L(h) = Theta + h L1 + h^2/2 L2 by implicit differentiation of
//     exp(L(h)) = exp(Theta) exp(rho(h)): with the body expansion of exp,
//        exp(X0)^{-1} exp(X0 + h X1 + h^2/2 X2) = exp(h Psi(X1) + h^2/2 (Psi(X2) + quad(X1))),
//     L1 = Psi^{-1}(rho1) and L2 = Psi^{-1}(rho2 - quad(L1)).
//  4. M(h) = (u + h) L(h) and exp(M(h)) by the same expansion at X0 = u Theta;
//     finally G = A Q exp(u Theta) Q^T and its body jet by BCH again.
// Psi and quad are the first and second Frechet derivatives of exp
// (Daleckii-Krein) in the complex eigenbasis F of Theta (per 2 x 2 block the
// columns (1, -i)/sqrt 2, (1, i)/sqrt 2, eigenvalues mu = +-i t), which is
// known in closed form once Q is: Psi(X)_ij = phi(mu_j - mu_i) X_ij with
// phi(z) = (e^z - 1)/z, and
//     quad(X)_ij = 2 e^{-mu_i} sum_k exp[mu_i, mu_k, mu_j] X_ik X_kj - (Psi(X)^2)_ij
// with the second divided differences of exp. Why this method: the Schur
// form of R0 is needed anyway for the log, and the same basis diagonalises
// both log R0 and u log R0, so one decomposition per geodesic serves the log,
// the exp and all their derivatives; every first-order operator is then an
// entrywise product, and the eigenvalues lie on the imaginary axis, where
// the divided differences of exp have simple, bounded closed forms (no
// inverse scaling and squaring, no Newton iterations, no Pade). Divided
// differences of log come for free as reciprocals (step 3), so only exp's
// are ever evaluated.
//
// The sum over k is n^3 per matrix; it is reduced to two real matrix
// products by the identity (mu_i - mu_j) sum_k exp[mu_i, mu_k, mu_j] X_ik X_kj
// = (E Psi(X) X - X E Psi(X))_ij, E = exp(X0) (since exp[mu_i, mu_k] X_ik =
// (E Psi(X))_ik), computed in the real basis Q where E is a block rotation.
// It divides by mu_i - mu_j, so it is used only for pairs at least
// kConfluent apart (cancellation costs at most a factor 1/kConfluent = 10
// over rounding). Pairs closer than that (always i = j; near the identity
// all of them) sum over k explicitly: exp[mu_i, mu_k, mu_j] is formed from
// the first divided differences divided by mu_i - mu_k where k is at least
// kConfluent away, else from the Taylor series of exp[0, a, b] (all three
// points then lie within kConfluent of each other).
//
// Accuracy: the log's derivative Psi^{-1} has norm ~ pi / (pi - t) for a
// block of angle t, so any algorithm's rounding is amplified by that much
// near the cut locus (generic path included); elsewhere the results agree
// with the generic path to ~1e-14 relative (tests/test_so_n_jets.cpp).
#include "bezier_so_n.hpp"

#include <cmath>
#include <complex>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "riembez/geometry/numerics.hpp"
#include "riembez/geometry/so_n.hpp"

namespace riembez::detail {
namespace {

using Cplx = std::complex<double>;
template <int N>
using MatN = Eigen::Matrix<double, N, N>;
template <int N>
using CMatN = Eigen::Matrix<Cplx, N, N>;

constexpr double kInvSqrt2 = 0.70710678118654752440084436210484903928;
/// Eigenvalue pairs closer than this (in angle) are confluent (see the file
/// comment): the commutator identity would divide by less than this.
constexpr double kConfluent = 0.05;

/// 1/m!, m = 0..kFactorials - 1, for the two series below.
constexpr int kFactorials = 2 * numerics::kSeriesTerms + 2;
struct InvFactorials {
  double v[kFactorials];
  constexpr InvFactorials() : v() {
    double f = 1.0;
    for (int m = 0; m < kFactorials; ++m) {
      v[m] = 1.0 / f;
      f *= m + 1;
    }
  }
};
constexpr InvFactorials kInvFact{};

/// sin(x)/x as a function of x2 = x^2 < numerics::kSeriesThresholdSq: the
/// series of numerics::sinc_sq (same branch point and number of terms) with
/// its coefficients from the table. numerics::sinc_sq itself is generic over
/// Taylor2 and forms 1/(2k+1)! at run time, too slow for n^2 entries per
/// geodesic.
double sinc_series(double x2) {
  return numerics::horner_series(x2, [](int k) { return (k % 2 ? -1.0 : 1.0) * kInvFact.v[2 * k + 1]; });
}

/// The Taylor series of the second divided difference
/// exp[0, i a, i b] = sum_r i^r h_r(a, b) / (r+2)!, h_r the complete
/// homogeneous polynomial of degree r (h_r = b h_{r-1} + a^r). For
/// |a|, |b| <= m, |h_r| <= (r+1) m^r; the loop stops when that bound is below
/// 2^-60 (the sum is ~1/2), after at most kSeriesMax terms (enough for
/// m = kConfluent: (r+1) m^r/(r+2)! < 1e-18 at r = 10).
constexpr int kSeriesMax = 12;
static_assert(kSeriesMax + 2 < kFactorials);
Cplx exp_dd2_series(double a, double b) {
  const double m = std::max(std::abs(a), std::abs(b));
  double re = kInvFact.v[2], im = 0.0, h = 1.0, ar = 1.0, mr = 1.0;
  for (int r = 1; r <= kSeriesMax; ++r) {
    ar *= a;
    mr *= m;
    h = b * h + ar;
    const double term = h * kInvFact.v[r + 2];
    switch (r % 4) {
      case 1: im += term; break;
      case 2: re -= term; break;
      case 3: im -= term; break;
      default: re += term; break;
    }
    if ((r + 1) * mr * kInvFact.v[r + 2] < 0x1p-60) break;
  }
  return {re, im};
}

/// The real Schur basis of a rotation R = Q exp(Theta) Q^T (see the file
/// comment): lead[k] marks the first index of a 2 x 2 block (k, k + 1), of
/// angle theta[k] = t, theta[k + 1] = -t (the eigenvalues e^{+-it} in the
/// complex basis F); other indices are 1 x 1 blocks, theta = 0.
template <int N>
struct Basis {
  MatN<N> Q;
  bool lead[N];
  double theta[N];
};

/// False near the cut locus (or if the Schur iteration failed).
template <int N>
bool decompose(const MatN<N>& R, Basis<N>& b) {
  const Eigen::RealSchur<MatN<N>> schur(R);
  if (schur.info() != Eigen::Success) return false;
  const MatN<N>& T = schur.matrixT();
  b.Q = schur.matrixU();
  for (int k = 0; k < N;) {
    if (k + 1 < N && T(k + 1, k) != 0.0) {
      const double t = std::atan2(0.5 * (T(k + 1, k) - T(k, k + 1)), 0.5 * (T(k, k) + T(k + 1, k + 1)));
      if (so::kPi - std::abs(t) < SoNBezierJets::kCutLocusMargin) return false;
      b.lead[k] = true;
      b.lead[k + 1] = false;
      b.theta[k] = t;
      b.theta[k + 1] = -t;
      k += 2;
    } else {
      if (T(k, k) < 0.0) return false;  // a real eigenvalue -1: angle pi
      b.lead[k] = false;
      b.theta[k] = 0.0;
      ++k;
    }
  }
  return true;
}

/// exp(s Theta) of a basis: its eigenvalue angles psi = s theta, the block
/// rotations, and the table phi(i (psi_b - psi_a)) of Psi and its inverse.
template <int N>
struct Spectrum {
  const Basis<N>* basis = nullptr;
  double psi[N];
  Cplx half[N];         ///< e^{i psi / 2}
  double cs[N], sn[N];  ///< cos psi, sin psi at lead indices
  Cplx phi[N][N];
  Cplx inv_phi[N][N];  ///< 1/phi (used at s = 1: the log; |z| < 2 pi there)

  Spectrum(const Basis<N>& b, double s) : basis(&b) {
    for (int k = 0; k < N; ++k) {
      psi[k] = s * b.theta[k];
      if (k + 1 < N && b.lead[k]) {
        const double c = std::cos(0.5 * psi[k]), d = std::sin(0.5 * psi[k]);
        half[k] = {c, d};
        half[k + 1] = {c, -d};
        cs[k] = (c - d) * (c + d);
        sn[k] = 2.0 * c * d;
      } else if (k == 0 || !b.lead[k - 1]) {
        half[k] = 1.0;
      }
    }
    // phi(iz) = e^{iz/2} sin(z/2)/(z/2), z = psi_b - psi_a: the phase from the
    // half angles (absolute error ~eps), sin(x)/x from the series of
    // numerics.hpp below |x| = 1, else from the phase (no small divisor).
    for (int a = 0; a < N; ++a)
      for (int c = 0; c < N; ++c) {
        const double x = 0.5 * (psi[c] - psi[a]);
        const Cplx ph = half[c] * std::conj(half[a]);
        const double sinc = x * x < numerics::kSeriesThresholdSq ? sinc_series(x * x) : ph.imag() / x;
        phi[a][c] = ph * sinc;
        inv_phi[a][c] = std::conj(ph) / sinc;
      }
  }
  /// e^{-mu_a} = e^{-i psi_a}.
  Cplx inv_eig(int a) const { return std::conj(half[a] * half[a]); }

  /// X <- E X, X <- X E, X <- E^T X E for the block rotation E = exp(s Theta).
  void rotate_left(MatN<N>& X) const {
    for (int k = 0; k + 1 < N; ++k)
      if (basis->lead[k]) {
        const Eigen::Matrix<double, 1, N> r0 = X.row(k), r1 = X.row(k + 1);
        X.row(k) = cs[k] * r0 - sn[k] * r1;
        X.row(k + 1) = sn[k] * r0 + cs[k] * r1;
      }
  }
  void rotate_left_transposed(MatN<N>& X) const {
    for (int k = 0; k + 1 < N; ++k)
      if (basis->lead[k]) {
        const Eigen::Matrix<double, 1, N> r0 = X.row(k), r1 = X.row(k + 1);
        X.row(k) = cs[k] * r0 + sn[k] * r1;
        X.row(k + 1) = -sn[k] * r0 + cs[k] * r1;
      }
  }
  void rotate_right(MatN<N>& X) const {
    for (int k = 0; k + 1 < N; ++k)
      if (basis->lead[k]) {
        const Eigen::Matrix<double, N, 1> c0 = X.col(k), c1 = X.col(k + 1);
        X.col(k) = cs[k] * c0 + sn[k] * c1;
        X.col(k + 1) = -sn[k] * c0 + cs[k] * c1;
      }
  }
  void conjugate(MatN<N>& X) const {
    rotate_left_transposed(X);
    rotate_right(X);
  }
};

/// F^H X F and Re(F Z F^H): between the real basis Q and the complex
/// eigenbasis; F is block diagonal, so both are O(n^2).
template <int N>
void to_complex(const Basis<N>& b, const MatN<N>& X, CMatN<N>& Z) {
  for (int j = 0; j < N;) {
    if (j + 1 < N && b.lead[j]) {
      for (int i = 0; i < N; ++i) {
        Z(i, j) = Cplx(X(i, j), -X(i, j + 1)) * kInvSqrt2;
        Z(i, j + 1) = Cplx(X(i, j), X(i, j + 1)) * kInvSqrt2;
      }
      j += 2;
    } else {
      for (int i = 0; i < N; ++i) Z(i, j) = X(i, j);
      ++j;
    }
  }
  const Cplx I(0.0, 1.0);
  for (int i = 0; i + 1 < N; ++i)
    if (b.lead[i])
      for (int j = 0; j < N; ++j) {
        const Cplx y0 = Z(i, j), y1 = I * Z(i + 1, j);
        Z(i, j) = (y0 + y1) * kInvSqrt2;
        Z(i + 1, j) = (y0 - y1) * kInvSqrt2;
      }
}

template <int N>
void to_real(const Basis<N>& b, const CMatN<N>& Z, MatN<N>& X) {
  CMatN<N> W = Z;
  const Cplx I(0.0, 1.0);
  for (int i = 0; i + 1 < N; ++i)
    if (b.lead[i])
      for (int j = 0; j < N; ++j) {
        const Cplx z0 = Z(i, j), z1 = Z(i + 1, j);
        W(i, j) = (z0 + z1) * kInvSqrt2;
        W(i + 1, j) = I * (z1 - z0) * kInvSqrt2;
      }
  for (int j = 0; j < N;) {
    if (j + 1 < N && b.lead[j]) {
      for (int i = 0; i < N; ++i) {
        X(i, j) = (W(i, j).real() + W(i, j + 1).real()) * kInvSqrt2;
        X(i, j + 1) = (W(i, j + 1).imag() - W(i, j).imag()) * kInvSqrt2;
      }
      j += 2;
    } else {
      for (int i = 0; i < N; ++i) X(i, j) = W(i, j).real();
      ++j;
    }
  }
}

/// quad(X) of the file comment at X0 = s Theta, in the complex basis, given
/// X (real basis and complex) and Y = Psi(X) (real basis).
template <int N>
void quad(const Spectrum<N>& sp, const MatN<N>& Y, const MatN<N>& X, const CMatN<N>& Xc, CMatN<N>& out) {
  const Basis<N>& b = *sp.basis;
  MatN<N> EY = Y;
  sp.rotate_left(EY);
  MatN<N> C;
  C.noalias() = EY.lazyProduct(X);
  C.noalias() -= X.lazyProduct(EY);
  MatN<N> Y2;
  Y2.noalias() = Y.lazyProduct(Y);
  CMatN<N> Cc, Y2c;
  to_complex(b, C, Cc);
  to_complex(b, Y2, Y2c);
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) {
      const double d = sp.psi[i] - sp.psi[j];
      if (std::abs(d) >= kConfluent) {
        // 2 e^{-mu_i} C_ij / (mu_i - mu_j), mu_i - mu_j = i d
        out(i, j) = sp.inv_eig(i) * Cc(i, j) * Cplx(0.0, -2.0 / d) - Y2c(i, j);
        continue;
      }
      // e^{-mu_i} exp[mu_i, mu_k, mu_j] = exp[0, mu_k - mu_i, mu_j - mu_i]
      const double dj = sp.psi[j] - sp.psi[i];
      const Cplx hj = sp.half[j] * std::conj(sp.half[i]);
      const Cplx wj = hj * hj;  // e^{mu_j - mu_i}
      Cplx s = 0.0;
      for (int k = 0; k < N; ++k) {
        const double dk = sp.psi[k] - sp.psi[i];
        Cplx c;
        if (std::abs(dk) >= kConfluent) {
          // exp[mu_i, mu_j, mu_k] = (exp[mu_i, mu_j] - exp[mu_j, mu_k]) / (mu_i - mu_k)
          c = (sp.phi[i][j] - wj * sp.phi[j][k]) * Cplx(0.0, 1.0 / dk);
        } else {
          c = exp_dd2_series(dk, dj);
        }
        s += c * (Xc(i, k) * Xc(k, j));
      }
      out(i, j) = 2.0 * s - Y2c(i, j);
    }
}

/// A de Casteljau point with its body jet: P(u + h) = g exp(h w1 + h^2/2 w2 + O(h^3)).
template <int N>
struct Point {
  MatN<N> g, w1, w2;
  bool w2_zero = true;
};

/// Q^T X Q and Q X Q^T. Every product here is a coefficient-based (lazy)
/// product: for n >= 7 Eigen would otherwise use its packed GEMM kernel,
/// several times slower at these sizes.
template <int N>
void into_basis(const MatN<N>& Q, const MatN<N>& X, MatN<N>& out) {
  const MatN<N> t = X.lazyProduct(Q);
  out.noalias() = Q.transpose().lazyProduct(t);
}
template <int N>
void out_of_basis(const MatN<N>& Q, const MatN<N>& X, MatN<N>& out) {
  const MatN<N> t = Q.lazyProduct(X);
  out.noalias() = t.lazyProduct(Q.transpose());
}

/// [X, Y] for skew X, Y: XY - (XY)^T.
template <int N>
MatN<N> commutator(const MatN<N>& X, const MatN<N>& Y) {
  MatN<N> P;
  P.noalias() = X.lazyProduct(Y);
  return P - P.transpose();
}

/// G = A exp(u log(A^T B)) with its body jet up to `order`; false near the
/// cut locus.
template <int N>
bool geodesic_step(const Point<N>& A, const Point<N>& B, double u, int order, Point<N>& G) {
  Basis<N> b;
  const MatN<N> R0 = A.g.transpose().lazyProduct(B.g);
  if (!decompose(R0, b)) return false;
  const MatN<N>& Q = b.Q;
  const Spectrum<N> ex(b, u);
  MatN<N> AQ;
  AQ.noalias() = A.g.lazyProduct(Q);
  ex.rotate_right(AQ);
  G.g.noalias() = AQ.lazyProduct(Q.transpose());
  if (order == 0) return true;

  const Spectrum<N> lg(b, 1.0);
  MatN<N> t, a1, b1;
  into_basis(Q, A.w1, a1);
  into_basis(Q, B.w1, b1);
  MatN<N> x1 = a1;
  lg.conjugate(x1);
  x1 = -x1;
  const MatN<N> rho1 = x1 + b1;
  CMatN<N> rho1c, L1c, M1c;
  to_complex(b, rho1, rho1c);
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) L1c(i, j) = rho1c(i, j) * lg.inv_phi[i][j];
  MatN<N> L1, M1, nu1;
  to_real(b, L1c, L1);
  M1 = u * L1;
  M1c = u * L1c;
  for (int k = 0; k < N; ++k) {
    M1c(k, k) += Cplx(0.0, b.theta[k]);
    if (k + 1 < N && b.lead[k]) {
      M1(k + 1, k) += b.theta[k];
      M1(k, k + 1) -= b.theta[k];
    }
  }
  CMatN<N> nu1c;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) nu1c(i, j) = ex.phi[i][j] * M1c(i, j);
  to_real(b, nu1c, nu1);
  MatN<N> y1 = a1;
  ex.conjugate(y1);
  out_of_basis(Q, MatN<N>(y1 + nu1), G.w1);
  G.w2_zero = true;
  if (order == 1) return true;

  MatN<N> rho2 = b1 * 0.0, a2 = b1 * 0.0;
  if (!A.w2_zero) {
    into_basis(Q, A.w2, a2);
    rho2 = a2;
    lg.conjugate(rho2);
    rho2 = -rho2;
  }
  if (!B.w2_zero) {
    into_basis(Q, B.w2, t);
    rho2 += t;
  }
  rho2 += commutator(x1, b1);
  CMatN<N> q, rho2c, M2c;
  quad(lg, rho1, L1, L1c, q);
  to_complex(b, rho2, rho2c);
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) M2c(i, j) = 2.0 * L1c(i, j) + u * ((rho2c(i, j) - q(i, j)) * lg.inv_phi[i][j]);
  quad(ex, nu1, M1, M1c, q);
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) q(i, j) += ex.phi[i][j] * M2c(i, j);
  MatN<N> nu2;
  to_real(b, q, nu2);
  if (!A.w2_zero) {
    ex.conjugate(a2);
    nu2 += a2;
  }
  nu2 += commutator(y1, nu1);
  out_of_basis(Q, nu2, G.w2);
  G.w2_zero = false;
  return true;
}

template <int N>
class SoNJets final : public SoNBezierJets {
 public:
  SoNJets(const std::vector<double>& points, const std::vector<std::size_t>& offset) {
    const std::size_t S = offset.size() - 1;
    segments_.resize(S);
    for (std::size_t i = 0; i < S; ++i) {
      Segment& seg = segments_[i];
      seg.degree = static_cast<int>(offset[i + 1] - offset[i]);
      seg.first_leg = legs_.size();
      seg.ok = seg.degree >= 1 && seg.degree <= kMaxDegree;
      for (int j = 0; seg.ok && j < seg.degree; ++j) {
        const Eigen::Map<const MatN<N>> b0(points.data() + (offset[i] + j) * N * N);
        const Eigen::Map<const MatN<N>> b1(points.data() + (offset[i] + j + 1) * N * N);
        Leg leg;
        if (!decompose(MatN<N>(b0.transpose() * b1), leg.basis)) {
          seg.ok = false;
          break;
        }
        const MatN<N>& Q = leg.basis.Q;
        MatN<N> theta = MatN<N>::Zero();
        for (int k = 0; k + 1 < N; ++k)
          if (leg.basis.lead[k]) theta(k + 1, k) = leg.basis.theta[k], theta(k, k + 1) = -leg.basis.theta[k];
        leg.X = Q * theta * Q.transpose();
        leg.X = 0.5 * (leg.X - leg.X.transpose()).eval();
        leg.C = b0 * Q;
        legs_.push_back(leg);
      }
      if (!seg.ok) legs_.resize(seg.first_leg);
    }
  }

  bool jet(int i, double u, double dudt, int order, double* value, double* velocity,
           double* acceleration) const override {
    const Segment& seg = segments_[static_cast<std::size_t>(i)];
    if (!seg.ok) return false;
    Point<N> level[kMaxDegree];
    for (int j = 0; j < seg.degree; ++j) {
      const Leg& leg = legs_[seg.first_leg + static_cast<std::size_t>(j)];
      const Spectrum<N> ex(leg.basis, u);
      MatN<N> C = leg.C;
      ex.rotate_right(C);
      level[j].g.noalias() = C.lazyProduct(leg.basis.Q.transpose());
      level[j].w1 = leg.X;
      level[j].w2_zero = true;
    }
    for (int m = seg.degree - 1; m >= 1; --m)
      for (int j = 0; j < m; ++j) {
        Point<N> next;
        if (!geodesic_step(level[j], level[j + 1], u, order, next)) return false;
        level[j] = next;
      }
    const Point<N>& p = level[0];
    Eigen::Map<MatN<N>> out_value(value);
    out_value = p.g;
    if (order >= 1) {
      Eigen::Map<MatN<N>> out_velocity(velocity);
      out_velocity.noalias() = p.g.lazyProduct(p.w1) * dudt;
    }
    if (order >= 2) {
      Eigen::Map<MatN<N>> out_acceleration(acceleration);
      if (p.w2_zero)
        out_acceleration.setZero();
      else
        out_acceleration.noalias() = p.g.lazyProduct(p.w2) * (dudt * dudt);
    }
    return true;
  }

 private:
  /// A first-level leg: b_j exp(u X_j) = C exp(u Theta) Q^T, C = b_j Q.
  struct Leg {
    Basis<N> basis;
    MatN<N> X, C;
  };
  struct Segment {
    int degree = 0;
    std::size_t first_leg = 0;
    bool ok = false;
  };
  std::vector<Leg> legs_;
  std::vector<Segment> segments_;
};

}  // namespace

std::unique_ptr<SoNBezierJets> SoNBezierJets::make(int n, const std::vector<double>& points,
                                                   const std::vector<std::size_t>& offset) {
  switch (n) {
    case 4: return std::make_unique<SoNJets<4>>(points, offset);
    case 5: return std::make_unique<SoNJets<5>>(points, offset);
    case 6: return std::make_unique<SoNJets<6>>(points, offset);
    case 7: return std::make_unique<SoNJets<7>>(points, offset);
    case 8: return std::make_unique<SoNJets<8>>(points, offset);
    default: return nullptr;
  }
}

}  // namespace riembez::detail
