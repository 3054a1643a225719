#pragma once
// Procedural surface textures of the table and the wall: pure functions of (texture, position), so
// that a texture is the same in every frame and on every thread. Positions are in the surface's own
// plane, metres (table: world x, y; wall: world x, z).

#include <cstdint>

#include <Eigen/Core>

#include "glassbench/simulator/scene.h"

namespace glassbench::sim {

// Linear RGB albedo at `p` (metres in the surface plane), each channel in [0, 1]. Uniform: `color`;
// wood: grain bands across y every `feature_size` metres, distorted by seeded value noise, about
// `color` on average; painting: a seeded field of colour blobs of size `feature_size` around
// `color`; desk: the wood with, in each seeded 0.5 m cell, a sheet of printed paper (A4, albedo
// 0.8, lines of dark word blocks 2.5 mm high every 6 mm), a keyboard (0.44 x 0.14 m of black
// plastic, albedo 0.04, keys 15 mm every 19 mm, albedo 0.08, each with a light legend) or nothing,
// at a seeded place and angle inside the cell (the printed and dark things a real desk's Canny
// edges and depth dropouts come from; docs/realism.md).
Eigen::Vector3d TextureAlbedo(const SurfaceTexture& texture, const Eigen::Vector2d& p);

// Near-infrared albedo at `p`: `ir_albedo` modulated by the texture's brightness relative to its
// mean (a darker grain line is darker in IR too), in [0, 1].
double TextureIrAlbedo(const SurfaceTexture& texture, const Eigen::Vector2d& p);

// TextureAlbedo and TextureIrAlbedo of one texture at many points (the same values, bit for bit):
// the hashed keys of its noise, which depend on the texture alone, computed once. What RayScene
// shades the table and the wall with.
class TextureSampler {
 public:
  explicit TextureSampler(const SurfaceTexture& texture);
  Eigen::Vector3d Albedo(const Eigen::Vector2d& p) const;  // TextureAlbedo(texture, p)
  double IrAlbedo(const Eigen::Vector2d& p) const;         // TextureIrAlbedo(texture, p)

 private:
  double WoodFactor(const Eigen::Vector2d& p) const;
  Eigen::Vector3d PaintingColor(const Eigen::Vector2d& p) const;
  Eigen::Vector3d DeskColor(const Eigen::Vector2d& p) const;

  SurfaceTexture texture_;
  double mean_;                  // max(color.mean(), 1e-6), IrAlbedo's reference
  std::uint64_t heads_[9] = {};  // the noise keys' first mixes (texture.cc)
};

}  // namespace glassbench::sim
