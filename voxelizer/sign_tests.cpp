#include "voxelizer/sign_tests.h"

#include <utility>

namespace voxshell {

void SignTests::orient() {
  edges_ = edge_runs(vertices_.size(), triangles_);
  orientation_ = orient_faces(vertices_, triangles_, &edges_);
  if (!orientation_.flips) return;
  oriented_ = triangles_;
  for (size_t t = 0; t < oriented_.size(); ++t)
    if (orientation_.flipped[t]) std::swap(oriented_[t][1], oriented_[t][2]);
}

void SignTests::build_winding() {
  winding_ = std::make_unique<FastWindingNumber>(vertices_, orientation_.flips ? oriented_ : triangles_);
}

void SignTests::build_flood_signs() {
  pseudo_ = std::make_unique<PseudonormalSign>(vertices_, triangles_, &orientation_.flipped, &edges_);
  if (!pseudo_->closed()) build_winding();
}

bool SignTests::build_union_pseudonormals() {
  pseudo_ = std::make_unique<PseudonormalSign>(vertices_, triangles_, &orientation_.flipped, &edges_);
  if (!pseudo_->closed()) pseudo_.reset();
  return pseudo_ != nullptr;
}

}  // namespace voxshell
