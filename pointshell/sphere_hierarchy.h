// A hierarchy of bounding spheres over a point shell, stored breadth-first so that it runs coarse to fine (in
// the manner of the sphere-tree of G. Bradshaw & C. O'Sullivan, "Adaptive medial-axis approximation for
// sphere-tree construction", TOG 2004, and the point-shell hierarchies of J. Barbic & D. James, "Six-DoF
// Haptic Rendering of Contact Between Geometrically Complex Reduced Deformable Models", IEEE ToH 2008, and M.
// Sagardia et al.): each cluster is split in two along the longest side of its points' box at the median,
// twice, into four children, down to at most 8 points a leaf. Points are reordered so that every cluster is a
// contiguous range; its sphere is centered on its box and reaches its farthest point (rounded outwards in
// float); its representative is the point nearest to its centroid, which can stand in for the cluster under a
// point budget.
#pragma once
#include <array>
#include <vector>

#include "voxshell/pointshell.h"

namespace voxshell {

// Reorders points and normals (together) and returns the nodes, root first, children after their parent.
std::vector<vs_pointshell_node> build_sphere_hierarchy(std::vector<std::array<float, 3>>& points,
                                                       std::vector<std::array<float, 3>>& normals);

}  // namespace voxshell
