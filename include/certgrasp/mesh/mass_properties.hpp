#pragma once
// Exact solid volume and centroid of a closed mesh (design.md section 1, reference point c), the
// outward orientation repair, and the automatic torque scale rho.

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/mesh/mesh.hpp"
#include "certgrasp/vec3.hpp"

namespace certgrasp {

/// Volume and centroid of the solid bounded by a closed mesh, exact rationals.
struct SolidProperties {
  Exact volume;         ///< signed: sum over faces of a.(b x c)/6 (file units cubed);
                        ///< positive for outward counter-clockwise faces
  Vec3<Exact> centroid; ///< sum_f vol_f (a+b+c)/4 / volume (file units); independent of the sign
};

/// Exact volume and centroid. Throws GeometryError if the mesh is not closed or not consistently
/// oriented (the message gives the boundary / non-manifold / inconsistent edge counts), or if the
/// volume is zero. Linear time in mpz arithmetic (a 100k-face mesh takes a few milliseconds).
SolidProperties solid_properties(const Mesh& mesh);

/// Makes a closed, consistently oriented mesh outward oriented: if its exact signed volume is
/// negative, reverses every face ((a,b,c) -> (a,c,b)) and appends a note to mesh.notes.
/// Throws GeometryError as solid_properties does (an open mesh has no outside).
void orient_outward(Mesh& mesh);

/// The largest Euclidean distance from `center` to a vertex of the mesh, rounded up to a double
/// (the smallest double r with r >= that distance, certified exactly via r*r >= d^2), returned as
/// an exact rational. Throws GeometryError if the mesh has no vertex or every vertex equals
/// `center` (rho must be positive).
Exact auto_rho(const Mesh& mesh, const Vec3<Exact>& center);

}  // namespace certgrasp
