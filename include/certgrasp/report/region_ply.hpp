#pragma once
/// @file
/// The object with its independent contact regions coloured, as PLY (viewable in MeshLab): one
/// colour per finger's region, the starting contacts black, every other point grey. Faces carry
/// the colours for face contact points, vertices for vertex points, and a point cloud is written
/// as coloured points.

#include <array>
#include <string>
#include <vector>

#include "certgrasp/grasp_object.hpp"

namespace certgrasp::report {

using Rgb = std::array<unsigned char, 3>;

/// The colour of finger i's region: region_palette()[i % size].
const std::vector<Rgb>& region_palette();
/// The colour of points in no region.
inline constexpr Rgb kBackgroundColor{200, 200, 200};
/// The colour of the starting contacts.
inline constexpr Rgb kContactColor{20, 20, 20};

/// One colour per point of `object`: regions in order (a point in two regions takes the later
/// one's colour), then the contacts. Throws InputError for a point index out of range.
std::vector<Rgb> region_colors(const GraspObject& object, const std::vector<std::vector<int>>& regions,
                               const std::vector<int>& contacts);

/// Writes the coloured PLY of the regions to `path` atomically. Throws InputError for a point
/// index out of range and FileError when the file cannot be written.
void write_region_ply(const std::string& path, const GraspObject& object,
                      const std::vector<std::vector<int>>& regions, const std::vector<int>& contacts);

}  // namespace certgrasp::report
