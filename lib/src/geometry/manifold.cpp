#include "riembez/geometry/manifold.hpp"

#include <cctype>
#include <optional>

#include "riembez/core/error.hpp"
#include "riembez/geometry/geometries.hpp"
#include "riembez/geometry/manifold_model.hpp"

namespace riembez {
namespace {

/// The canonical spec form of a geometry: "S^d", "SO(n)", "Gr(n,k)".
template <template <typename> class Geo>
std::string spec_form() {
  using G = Geo<double>;
  const char* letters = G::kSizeCount == 1 ? (G::kPowerSpec ? "d" : "n") : "n,k";
  if (std::string(G::kFamily) == "R") letters = "m";
  return std::string(G::kFamily) + (G::kPowerSpec ? "^" : "(") + letters + (G::kPowerSpec ? "" : ")");
}

std::string lower(const std::string& s) {
  std::string out;
  for (char c : s) out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

/// The sizes of `spec` if it names Geo's family, e.g. {4, 2} for "Gr(4,2)".
/// Spaces, '(', ')' and '^' are ignored and case does not matter, so the
/// family is the leading letters and the rest must be kSizeCount integers
/// separated by commas. Throws InputError when the family matches but the
/// sizes do not.
template <template <typename> class Geo>
std::optional<std::vector<int>> parse_spec(const std::string& spec) {
  using G = Geo<double>;
  std::string s;
  for (char c : spec)
    if (!std::isspace(static_cast<unsigned char>(c)) && c != '(' && c != ')' && c != '^') s += c;
  s = lower(s);
  std::size_t letters = 0;
  while (letters < s.size() && std::isalpha(static_cast<unsigned char>(s[letters]))) ++letters;
  if (s.substr(0, letters) != lower(G::kFamily)) return std::nullopt;
  std::vector<int> sizes;
  std::string digits;
  const std::string rest = s.substr(letters) + ",";
  for (char c : rest) {
    if (c != ',') {
      if (!std::isdigit(static_cast<unsigned char>(c)) || digits.size() >= 4)
        throw InputError("", "cannot read the sizes in manifold name '" + spec + "' (expected " + spec_form<Geo>() + ")");
      digits += c;
      continue;
    }
    if (digits.empty())
      throw InputError("", "cannot read the sizes in manifold name '" + spec + "' (expected " + spec_form<Geo>() + ")");
    sizes.push_back(std::stoi(digits));
    digits.clear();
  }
  if (static_cast<int>(sizes.size()) != G::kSizeCount)
    throw InputError("", "manifold name '" + spec + "' needs " + std::to_string(G::kSizeCount) + " size" +
                             (G::kSizeCount == 1 ? "" : "s") + " (" + spec_form<Geo>() + ")");
  const std::string why = G::size_problem(sizes);
  if (!why.empty()) throw InputError("", why);
  return sizes;
}

template <template <typename> class... Geo>
ManifoldPtr make_from_list(const std::string& spec, GeometryList<Geo...>) {
  ManifoldPtr out;
  // The first geometry whose family matches builds the manifold.
  (void)((!out && [&] {
            if (auto sizes = parse_spec<Geo>(spec)) out = std::make_shared<ManifoldModel<Geo>>(*sizes);
            return true;
          }()) && ...);
  return out;
}

template <template <typename> class... Geo>
std::vector<std::string> forms_of(GeometryList<Geo...>) {
  return {spec_form<Geo>()...};
}

}  // namespace

std::vector<std::string> manifold_spec_forms() { return forms_of(Geometries{}); }

namespace {
/// Small valid sizes of Geo's family: 1..5, or pairs 1 <= k < n <= 5.
template <template <typename> class Geo>
std::vector<std::string> probes() {
  using G = Geo<double>;
  std::vector<std::vector<int>> sizes;
  for (int a = 1; a <= 5; ++a) {
    if (G::kSizeCount == 1) sizes.push_back({a});
    else
      for (int b = 1; b < a; ++b) sizes.push_back({a, b});
  }
  std::vector<std::string> out;
  for (const std::vector<int>& s : sizes)
    if (G::size_problem(s).empty()) out.push_back(G(s).name());
  return out;
}
template <template <typename> class... Geo>
std::vector<std::pair<std::string, std::vector<std::string>>> probes_of(GeometryList<Geo...>) {
  return {{spec_form<Geo>(), probes<Geo>()}...};
}
}  // namespace

std::vector<std::pair<std::string, std::vector<std::string>>> manifold_probe_specs() {
  return probes_of(Geometries{});
}

ManifoldPtr make_manifold(const std::string& spec) {
  if (ManifoldPtr m = make_from_list(spec, Geometries{})) return m;
  std::string known;
  for (const std::string& f : manifold_spec_forms()) known += (known.empty() ? "" : ", ") + f;
  throw InputError("", "unknown manifold '" + spec + "' (known: " + known + ")");
}

namespace {
template <template <typename> class Geo>
ManifoldPtr make_sized(int size) {
  const std::vector<int> sizes{size};
  const std::string why = Geo<double>::size_problem(sizes);
  if (!why.empty()) throw InputError("", why);
  return std::make_shared<ManifoldModel<Geo>>(sizes);
}
}  // namespace

ManifoldPtr make_special_orthogonal(int n) { return make_sized<SpecialOrthogonal>(n); }
ManifoldPtr make_euclidean(int m) { return make_sized<Euclidean>(m); }

TangentFrame tangent_frame(const Manifold& M, const Mat& p) {
  const int d = M.dim(), a = M.rows() * M.cols();
  TangentFrame f{Mat(a, d), Mat(d, a)};
  for (int k = 0; k < d; ++k) {
    const Mat v = M.from_coordinates(p, Eigen::VectorXd::Unit(d, k));
    f.B.col(k) = Eigen::Map<const Eigen::VectorXd>(v.data(), a);
  }
  for (int k = 0; k < a; ++k) {
    Mat e = Mat::Zero(M.rows(), M.cols());
    e.data()[k] = 1.0;
    f.C.col(k) = M.to_coordinates(p, M.project_tangent(p, e));
  }
  return f;
}

}  // namespace riembez
