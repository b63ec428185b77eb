#pragma once
/// @file
/// Exact solid volume and centroid of a closed mesh (docs/design.md section 1, reference point c), the
/// outward orientation repair, and the automatic torque scale rho.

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
/// oriented (the message gives the boundary / non-manifold / inconsistent edge counts), if a
/// connected component (faces joined by edges) or the whole encloses zero volume, or if its
/// components do not form a solid (see orient_outward): components must nest, with outward
/// components at even nesting depth and inward ones (cavities) at odd depth, or all exactly the
/// opposite (a wholly inward mesh: negative volume, the same centroid). Components are assumed
/// not to intersect each other (not checked, as self-intersection is not). Linear time in mpz
/// arithmetic for one component (a 100k-face mesh takes a few milliseconds); with several, one
/// exact ray-crossing count per pair of components whose bounding boxes overlap. `topology`, if
/// given, must be mesh_topology(mesh) (computed here otherwise).
SolidProperties solid_properties(const Mesh& mesh, const MeshTopology* topology = nullptr);

/// Makes a closed, consistently oriented mesh outward oriented, per separate part: a part is an
/// outermost connected component with every component nested inside it. Nesting is decided
/// exactly (winding number of each component around a vertex of each other one). A part whose
/// outermost component has negative volume, with every nested component the opposite of the
/// outward rule (cavities outward), is reversed ((a,b,c) -> (a,c,b)) and a note is appended to
/// mesh.notes: "faces were inward-oriented (negative volume); all faces reversed" if every part
/// was, otherwise one note naming the reversed parts. A disjoint inward component is therefore a
/// solid with reversed faces, never a cavity; an inward component inside an outward one is a
/// cavity and kept. Throws GeometryError as solid_properties does (an open mesh has no outside),
/// and for a nested component oriented against the rule (an outward shell inside an outward
/// component: a cavity with reversed faces and an overlapping second shell cannot be told
/// apart), for components that touch so that nesting is undecidable, or that do not nest.
/// Returns solid_properties of the oriented mesh (from the same pass). `topology`, if given, must
/// be mesh_topology(mesh) (reversing faces does not change it).
SolidProperties orient_outward(Mesh& mesh, const MeshTopology* topology = nullptr);

/// The largest Euclidean distance from `center` to a vertex used by a face (vertices no face
/// uses are ignored; a mesh without faces, such as a point cloud's points, uses all its
/// vertices), rounded up to a double (the smallest double r with r >= that distance, certified
/// exactly via r*r >= d^2), returned as an exact rational. Throws GeometryError if the mesh has
/// no vertex or every counted vertex equals `center` (rho must be positive).
Exact auto_rho(const Mesh& mesh, const Vec3<Exact>& center);

}  // namespace certgrasp
