#include "glassbench/simulator/texture.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "glassbench/simulator/random.h"

namespace glassbench::sim {
namespace {

// Smooth value noise in [0, 1] on the unit lattice: hashed corner values, smoothstep interpolation.
// A corner's value is ToUnit(HashValues({key, ix, iy})); the chain of mixes is unrolled here so
// that the four corners share its first steps (the same bits, a third of the mixes).
double ValueNoise(std::uint64_t key, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const std::uint64_t h_key = Mix64(HashValues({}) ^ Mix64(key));
  const std::uint64_t h_x0 = Mix64(h_key ^ Mix64(static_cast<std::uint64_t>(ix)));
  const std::uint64_t h_x1 = Mix64(h_key ^ Mix64(static_cast<std::uint64_t>(ix + 1)));
  const std::uint64_t m_y0 = Mix64(static_cast<std::uint64_t>(iy));
  const std::uint64_t m_y1 = Mix64(static_cast<std::uint64_t>(iy + 1));
  const double c00 = ToUnit(Mix64(h_x0 ^ m_y0)), c10 = ToUnit(Mix64(h_x1 ^ m_y0));
  const double c01 = ToUnit(Mix64(h_x0 ^ m_y1)), c11 = ToUnit(Mix64(h_x1 ^ m_y1));
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3.0 - 2.0 * tx), sy = ty * ty * (3.0 - 2.0 * ty);
  const double a = c00 + sx * (c10 - c00);
  const double b = c01 + sx * (c11 - c01);
  return a + sy * (b - a);
}

// Three octaves, normalised back to [0, 1].
double Fractal(std::uint64_t key, double x, double y) {
  return (4.0 * ValueNoise(key, x, y) + 2.0 * ValueNoise(Mix64(key ^ 1), 2.0 * x, 2.0 * y) +
          ValueNoise(Mix64(key ^ 2), 4.0 * x, 4.0 * y)) /
         7.0;
}

// Multiplicative brightness of the wood grain, mean about 1.
double WoodFactor(const SurfaceTexture& t, const Eigen::Vector2d& p) {
  const double s = std::max(t.feature_size, 1e-4);
  const std::uint64_t key = HashValues({t.seed, HashTag("wood")});
  // Grain lines run along x; the noise bends them and varies their spacing.
  const double warp = 1.5 * Fractal(key, p.x() / (6.0 * s), p.y() / s);
  const double phase = p.y() / s + warp;
  const double band = 0.5 + 0.5 * std::sin(2.0 * std::numbers::pi * phase);
  const double fine = ValueNoise(Mix64(key ^ 7), p.x() / (0.1 * s), p.y() / (0.02 * s));
  return 0.75 + 0.4 * std::pow(band, 3.0) + 0.15 * (fine - 0.5);
}

Eigen::Vector3d PaintingColor(const SurfaceTexture& t, const Eigen::Vector2d& p) {
  const double s = std::max(t.feature_size, 1e-4);
  const std::uint64_t key = HashValues({t.seed, HashTag("painting")});
  Eigen::Vector3d c;
  for (int k = 0; k < 3; ++k) {
    const double n = Fractal(Mix64(key + static_cast<std::uint64_t>(k)), p.x() / s, p.y() / s);
    // Contrast stretch: value noise clusters around 0.5.
    c[k] = std::clamp(0.5 + 2.2 * (n - 0.5), 0.0, 1.0);
  }
  return (t.color.array() * (0.3 + 1.4 * c.array())).matrix();
}

}  // namespace

Eigen::Vector3d TextureAlbedo(const SurfaceTexture& texture, const Eigen::Vector2d& p) {
  Eigen::Vector3d a = texture.color;
  switch (texture.kind) {
    case TextureKind::kUniform:
      break;
    case TextureKind::kWood:
      a = texture.color * WoodFactor(texture, p);
      break;
    case TextureKind::kPainting:
      a = PaintingColor(texture, p);
      break;
  }
  return a.cwiseMax(0.0).cwiseMin(1.0);
}

double TextureIrAlbedo(const SurfaceTexture& texture, const Eigen::Vector2d& p) {
  if (texture.kind == TextureKind::kUniform) return std::clamp(texture.ir_albedo, 0.0, 1.0);
  const double mean = std::max(texture.color.mean(), 1e-6);
  const double factor = TextureAlbedo(texture, p).mean() / mean;
  return std::clamp(texture.ir_albedo * factor, 0.0, 1.0);
}

}  // namespace glassbench::sim
