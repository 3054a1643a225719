#include "glassbench/simulator/texture.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "glassbench/simulator/random.h"

namespace glassbench::sim {
namespace {

// The first step of ValueNoise's chain of mixes for `key`, the same for every lattice point: a
// TextureSampler computes it once per key.
std::uint64_t NoiseHead(std::uint64_t key) { return Mix64(HashValues({}) ^ Mix64(key)); }

// The corner values of one lattice cell of one noise (`head`).
struct NoiseCell {
  std::uint64_t head = 0;
  std::int64_t ix = 0, iy = 0;
  bool filled = false;
  double c00 = 0.0, c10 = 0.0, c01 = 0.0, c11 = 0.0;
};

// The cell each noise of a texture (slot: the index of its head in TextureSampler) used last, per
// thread: neighbouring shading points mostly fall in the same cell of the coarser octaves, whose
// corners are then not hashed again. The values are pure functions of (head, ix, iy), so a hit
// returns exactly what hashing would.
thread_local NoiseCell last_cell[9];

// Smooth value noise in [0, 1] on the unit lattice: hashed corner values, smoothstep interpolation.
// A corner's value is ToUnit(HashValues({key, ix, iy})), `head` being NoiseHead(key); the chain of
// mixes is unrolled here so that the four corners share its first steps (the same bits, a third of
// the mixes).
double ValueNoise(std::uint64_t head, int slot, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  NoiseCell& cell = last_cell[slot];
  if (!cell.filled || cell.head != head || cell.ix != ix || cell.iy != iy) {
    const std::uint64_t h_x0 = Mix64(head ^ Mix64(static_cast<std::uint64_t>(ix)));
    const std::uint64_t h_x1 = Mix64(head ^ Mix64(static_cast<std::uint64_t>(ix + 1)));
    const std::uint64_t m_y0 = Mix64(static_cast<std::uint64_t>(iy));
    const std::uint64_t m_y1 = Mix64(static_cast<std::uint64_t>(iy + 1));
    cell.head = head;
    cell.ix = ix;
    cell.iy = iy;
    cell.filled = true;
    cell.c00 = ToUnit(Mix64(h_x0 ^ m_y0));
    cell.c10 = ToUnit(Mix64(h_x1 ^ m_y0));
    cell.c01 = ToUnit(Mix64(h_x0 ^ m_y1));
    cell.c11 = ToUnit(Mix64(h_x1 ^ m_y1));
  }
  const double c00 = cell.c00, c10 = cell.c10, c01 = cell.c01, c11 = cell.c11;
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3.0 - 2.0 * tx), sy = ty * ty * (3.0 - 2.0 * ty);
  const double a = c00 + sx * (c10 - c00);
  const double b = c01 + sx * (c11 - c01);
  return a + sy * (b - a);
}

// Three octaves of the noise of `key`, normalised back to [0, 1]; `heads` are the NoiseHead of
// key, Mix64(key ^ 1) and Mix64(key ^ 2), from slot `slot` of TextureSampler's heads on.
double Fractal(const std::uint64_t heads[3], int slot, double x, double y) {
  return (4.0 * ValueNoise(heads[0], slot, x, y) +
          2.0 * ValueNoise(heads[1], slot + 1, 2.0 * x, 2.0 * y) +
          ValueNoise(heads[2], slot + 2, 4.0 * x, 4.0 * y)) /
         7.0;
}

void FractalHeads(std::uint64_t key, std::uint64_t heads[3]) {
  heads[0] = NoiseHead(key);
  heads[1] = NoiseHead(Mix64(key ^ 1));
  heads[2] = NoiseHead(Mix64(key ^ 2));
}

}  // namespace

TextureSampler::TextureSampler(const SurfaceTexture& texture)
    : texture_(texture), mean_(std::max(texture.color.mean(), 1e-6)) {
  switch (texture.kind) {
    case TextureKind::kUniform:
      break;
    case TextureKind::kWood:
    case TextureKind::kDesk: {
      // Wood: the grain warp's fractal, then the fine noise; the desk's top is that wood, and its
      // cells are keyed by the fractal's first head (DeskColor).
      const std::uint64_t key = HashValues({texture.seed, HashTag("wood")});
      FractalHeads(key, heads_);
      heads_[3] = NoiseHead(Mix64(key ^ 7));
      break;
    }
    case TextureKind::kPainting: {
      // Painting: one fractal per channel.
      const std::uint64_t key = HashValues({texture.seed, HashTag("painting")});
      for (int k = 0; k < 3; ++k)
        FractalHeads(Mix64(key + static_cast<std::uint64_t>(k)), &heads_[3 * k]);
      break;
    }
  }
}

namespace {

constexpr double kDeskCell = 0.5;  // metres: one thing at most per cell
constexpr double kPaperAlbedo = 0.8, kInkAlbedo = 0.06;
constexpr double kKeyboardAlbedo = 0.04, kKeyAlbedo = 0.08, kLegendAlbedo = 0.5;

// A4 paper in its own frame (x along the 0.21 m width, y along the 0.297 m length, origin at the
// sheet's centre): the paper's albedo or the ink's. Lines of text every 6 mm inside 20 mm margins,
// each a run of words (2.5 mm high, 4-40 mm long, 2.5 mm apart), the line's end seeded.
double PaperAlbedo(std::uint64_t key, const Eigen::Vector2d& q) {
  const double x = q.x() + 0.105 - 0.02, y = 0.1485 - 0.02 - q.y();  // from the text's top left
  if (x < 0.0 || x > 0.17 || y < 0.0 || y > 0.257) return kPaperAlbedo;
  const auto line = static_cast<std::int64_t>(std::floor(y / 0.006));
  if (y - 0.006 * static_cast<double>(line) > 0.0025) return kPaperAlbedo;
  const std::uint64_t line_key = HashValues({key, 1, static_cast<std::uint64_t>(line)});
  if (ToUnit(HashValues({line_key, 0})) < 0.15) return kPaperAlbedo;  // a blank line
  const double end = 0.17 * (0.3 + 0.7 * ToUnit(HashValues({line_key, 1})));
  if (x > end) return kPaperAlbedo;
  // Words left to right: each 4-40 mm, then a 2.5 mm space.
  double start = 0.0;
  for (std::uint64_t word = 0; start <= x; ++word) {
    const double length = 0.004 + 0.036 * ToUnit(HashValues({line_key, 2, word}));
    if (x < start + length) return kInkAlbedo;
    start += length + 0.0025;
  }
  return kPaperAlbedo;
}

// A keyboard in its own frame (x along its 0.44 m, y along its 0.14 m, origin at its centre):
// black plastic, six rows of keys 15 mm wide every 19 mm, each key with a light legend stroke.
double KeyboardAlbedo(const Eigen::Vector2d& q) {
  const double x = q.x() + 0.22, y = q.y() + 0.07;
  if (x < 0.0 || x > 0.44 || y < 0.0 || y > 0.14) return -1.0;  // outside
  const double kx = x - 0.01, ky = y - 0.012;
  if (kx < 0.0 || ky < 0.0) return kKeyboardAlbedo;
  const double cx = std::fmod(kx, 0.019), cy = std::fmod(ky, 0.019);
  const double col = std::floor(kx / 0.019), row = std::floor(ky / 0.019);
  if (row > 5.0 || col > 21.0 || cx > 0.015 || cy > 0.015) return kKeyboardAlbedo;
  // The legend: a 1 mm stroke across the key's upper half.
  if (cx > 0.004 && cx < 0.011 && cy > 0.009 && cy < 0.010) return kLegendAlbedo;
  return kKeyAlbedo;
}

}  // namespace

Eigen::Vector3d TextureSampler::DeskColor(const Eigen::Vector2d& p) const {
  const double fx = std::floor(p.x() / kDeskCell), fy = std::floor(p.y() / kDeskCell);
  // Through a signed integer: a negative double converted straight to an unsigned one is undefined.
  const std::uint64_t cell =
      HashValues({heads_[0], static_cast<std::uint64_t>(static_cast<std::int64_t>(fx)),
                  static_cast<std::uint64_t>(static_cast<std::int64_t>(fy))});
  const double what = ToUnit(HashValues({cell, 0}));
  // The wood top where no thing covers it (its grain computed only there).
  const auto top = [&] { return Eigen::Vector3d(texture_.color * WoodFactor(p)); };
  if (what >= 0.65) return top();  // nothing in this cell
  const bool paper = what < 0.5;
  // The thing's centre and angle: a circle of the thing's half diagonal fits inside the cell.
  const double reach = paper ? 0.183 : 0.232;
  const double free = std::max(kDeskCell - 2.0 * reach, 0.0);
  const Eigen::Vector2d centre(
      (fx + 0.5) * kDeskCell + free * (ToUnit(HashValues({cell, 1})) - 0.5),
      (fy + 0.5) * kDeskCell + free * (ToUnit(HashValues({cell, 2})) - 0.5));
  const double angle = 2.0 * std::numbers::pi * ToUnit(HashValues({cell, 3}));
  const double c = std::cos(angle), s = std::sin(angle);
  const Eigen::Vector2d d = p - centre;
  const Eigen::Vector2d q(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  if (paper) {
    if (std::abs(q.x()) > 0.105 || std::abs(q.y()) > 0.1485) return top();
    return Eigen::Vector3d::Constant(PaperAlbedo(cell, q));
  }
  const double k = KeyboardAlbedo(q);
  return k < 0.0 ? top() : Eigen::Vector3d::Constant(k);
}

// Multiplicative brightness of the wood grain, mean about 1.
double TextureSampler::WoodFactor(const Eigen::Vector2d& p) const {
  const double s = std::max(texture_.feature_size, 1e-4);
  // Grain lines run along x; the noise bends them and varies their spacing.
  const double warp = 1.5 * Fractal(heads_, 0, p.x() / (6.0 * s), p.y() / s);
  const double phase = p.y() / s + warp;
  const double band = 0.5 + 0.5 * std::sin(2.0 * std::numbers::pi * phase);
  const double fine = ValueNoise(heads_[3], 3, p.x() / (0.1 * s), p.y() / (0.02 * s));
  return 0.75 + 0.4 * (band * band * band) + 0.15 * (fine - 0.5);
}

Eigen::Vector3d TextureSampler::PaintingColor(const Eigen::Vector2d& p) const {
  const double s = std::max(texture_.feature_size, 1e-4);
  Eigen::Vector3d c;
  for (int k = 0; k < 3; ++k) {
    const double n = Fractal(&heads_[3 * k], 3 * k, p.x() / s, p.y() / s);
    // Contrast stretch: value noise clusters around 0.5.
    c[k] = std::clamp(0.5 + 2.2 * (n - 0.5), 0.0, 1.0);
  }
  return (texture_.color.array() * (0.3 + 1.4 * c.array())).matrix();
}

Eigen::Vector3d TextureSampler::Albedo(const Eigen::Vector2d& p) const {
  Eigen::Vector3d a = texture_.color;
  switch (texture_.kind) {
    case TextureKind::kUniform:
      break;
    case TextureKind::kWood:
      a = texture_.color * WoodFactor(p);
      break;
    case TextureKind::kPainting:
      a = PaintingColor(p);
      break;
    case TextureKind::kDesk:
      a = DeskColor(p);
      break;
  }
  return a.cwiseMax(0.0).cwiseMin(1.0);
}

double TextureSampler::IrAlbedo(const Eigen::Vector2d& p) const {
  if (texture_.kind == TextureKind::kUniform) return std::clamp(texture_.ir_albedo, 0.0, 1.0);
  const double factor = Albedo(p).mean() / mean_;
  return std::clamp(texture_.ir_albedo * factor, 0.0, 1.0);
}

Eigen::Vector3d TextureAlbedo(const SurfaceTexture& texture, const Eigen::Vector2d& p) {
  return TextureSampler(texture).Albedo(p);
}

double TextureIrAlbedo(const SurfaceTexture& texture, const Eigen::Vector2d& p) {
  return TextureSampler(texture).IrAlbedo(p);
}

}  // namespace glassbench::sim
