#pragma once
// The one type list of geometry classes. The spec parser (make_manifold),
// the runtime model, the readers and the generators iterate over it; a new
// manifold is one scalar-generic class in its own header plus one entry
// here.
#include "riembez/geometry/euclidean.hpp"
#include "riembez/geometry/grassmann.hpp"
#include "riembez/geometry/hyperbolic.hpp"
#include "riembez/geometry/special_orthogonal.hpp"
#include "riembez/geometry/spd.hpp"
#include "riembez/geometry/sphere.hpp"

namespace riembez {

template <template <typename> class... Geo>
struct GeometryList {};

using Geometries = GeometryList<SpecialOrthogonal, Euclidean, Sphere, SymmetricPositiveDefinite, Grassmann,
                                 Hyperbolic>;

}  // namespace riembez
