#include "glassbench/datasets/gltf.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
// Debian's libtinygltf is a shared library built with stb_image and its own JSON: no implementation
// macros.
#include <tiny_gltf.h>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/library_message.h"

namespace glassbench::datasets {
namespace {

constexpr const char* kIorExtension = "KHR_materials_ior";
constexpr const char* kTransmissionExtension = "KHR_materials_transmission";
constexpr const char* kVolumeExtension = "KHR_materials_volume";
constexpr const char* kEmissiveStrengthExtension = "KHR_materials_emissive_strength";
constexpr const char* kLightsExtension = "KHR_lights_punctual";
// Parameters glTF has no field for (the near-infrared band, the Phong highlight) travel in material
// extras under this key, so that a written model reads back unchanged.
constexpr const char* kExtrasKey = "glassbench";

// `own` as an element's extras: {"glassbench": own} (OwnExtras reads it back).
tinygltf::Value OwnExtrasValue(const tinygltf::Value::Object& own) {
  tinygltf::Value::Object extras;
  extras[kExtrasKey] = tinygltf::Value(own);
  return tinygltf::Value(extras);
}

// The ratio of BK7's index at 850 nm to that at 587.6 nm (SENSORS.md); used to guess the
// near-infrared index of a glTF material, which only states the visible one.
constexpr double kIrOverVisibleIor = 1.510 / 1.5168;

const char* ModeName(int mode) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS:
      return "POINTS";
    case TINYGLTF_MODE_LINE:
      return "LINES";
    case TINYGLTF_MODE_LINE_LOOP:
      return "LINE_LOOP";
    case TINYGLTF_MODE_LINE_STRIP:
      return "LINE_STRIP";
    case TINYGLTF_MODE_TRIANGLES:
      return "TRIANGLES";
    case TINYGLTF_MODE_TRIANGLE_STRIP:
      return "TRIANGLE_STRIP";
    case TINYGLTF_MODE_TRIANGLE_FAN:
      return "TRIANGLE_FAN";
    default:
      return "unknown";
  }
}

std::size_t ComponentSize(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return 8;
    default:
      return 0;
  }
}

int NumComponents(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    default:
      return 0;
  }
}

// Reads one component and applies glTF's normalisation rule for normalized integer accessors
// (glTF 2.0 section 3.11: signed values map to max(c / (2^(n-1) - 1), -1), unsigned to c / (2^n -
// 1)).
double LoadComponent(const unsigned char* p, int component_type, bool normalized) {
  auto load = [p]<typename T>(T) {
    T value;
    std::memcpy(&value, p, sizeof(T));
    return value;
  };
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const double v = load(std::int8_t{});
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      const double v = load(std::uint8_t{});
      return normalized ? v / 255.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const double v = load(std::int16_t{});
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const double v = load(std::uint16_t{});
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_INT:
      return load(std::int32_t{});
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return load(std::uint32_t{});
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return load(float{});
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return load(double{});
    default:
      return 0.0;
  }
}

// Everything ReadGltf needs to name the place of a problem in its messages.
struct Context {
  std::string where;  // the file
  const tinygltf::Model* model = nullptr;
};

// Reads accessor `index` as `count x components` doubles, bounds-checking every byte it touches.
std::vector<double> ReadAccessor(const Context& ctx, int index, int components,
                                 const std::string& what) {
  const tinygltf::Model& model = *ctx.model;
  const std::string name = what + " (accessor " + std::to_string(index) + ")";
  if (index < 0 || index >= static_cast<int>(model.accessors.size())) {
    throw Error(ctx.where, name + ": accessor index out of range (the file has " +
                               std::to_string(model.accessors.size()) + " accessors)");
  }
  const tinygltf::Accessor& accessor = model.accessors[index];
  if (accessor.sparse.isSparse)
    throw Error(ctx.where, name + ": sparse accessors are not supported");
  const int have = NumComponents(accessor.type);
  if (have != components) {
    throw Error(ctx.where, name + ": expected " + std::to_string(components) +
                               " components per element (got type " +
                               std::to_string(accessor.type) + ")");
  }
  const std::size_t component_size = ComponentSize(accessor.componentType);
  if (component_size == 0) {
    throw Error(ctx.where,
                name + ": unknown component type " + std::to_string(accessor.componentType));
  }
  const std::size_t count = accessor.count;
  const std::size_t element_size = component_size * static_cast<std::size_t>(components);
  std::vector<double> values;
  if (accessor.bufferView < 0) {
    // glTF: an accessor without a buffer view (and not sparse) is all zeros. Cap the count to keep
    // a corrupt file from allocating unbounded memory.
    if (count > (std::size_t{1} << 28))
      throw Error(ctx.where, name + ": implausible count " + std::to_string(count));
    values.assign(count * components, 0.0);
    return values;
  }
  if (accessor.bufferView >= static_cast<int>(model.bufferViews.size())) {
    throw Error(ctx.where,
                name + ": bufferView " + std::to_string(accessor.bufferView) + " out of range");
  }
  const tinygltf::BufferView& view = model.bufferViews[accessor.bufferView];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size())) {
    throw Error(ctx.where, name + ": bufferView " + std::to_string(accessor.bufferView) +
                               " names buffer " + std::to_string(view.buffer) + ", out of range");
  }
  const std::vector<unsigned char>& buffer = model.buffers[view.buffer].data;
  if (view.byteOffset > buffer.size() || view.byteLength > buffer.size() - view.byteOffset) {
    throw Error(ctx.where, name + ": bufferView " + std::to_string(accessor.bufferView) +
                               " (offset " + std::to_string(view.byteOffset) + ", length " +
                               std::to_string(view.byteLength) + ") exceeds its buffer of " +
                               std::to_string(buffer.size()) + " bytes");
  }
  const std::size_t stride = view.byteStride == 0 ? element_size : view.byteStride;
  if (stride < element_size || stride % component_size != 0) {
    throw Error(ctx.where, name + ": byteStride " + std::to_string(view.byteStride) +
                               " is invalid for elements of " + std::to_string(element_size) +
                               " bytes");
  }
  if (count > 0) {
    // Overflow-safe form of offset + stride * (count - 1) + element_size <= byteLength.
    const std::size_t length = view.byteLength;
    const bool fits = accessor.byteOffset <= length &&
                      element_size <= length - accessor.byteOffset &&
                      (count - 1) <= (length - accessor.byteOffset - element_size) / stride;
    if (!fits) {
      throw Error(ctx.where, name + ": " + std::to_string(count) + " elements (offset " +
                                 std::to_string(accessor.byteOffset) + ", stride " +
                                 std::to_string(stride) + ") exceed bufferView " +
                                 std::to_string(accessor.bufferView) + " of " +
                                 std::to_string(length) + " bytes");
    }
  }
  values.resize(count * components);
  const unsigned char* base = buffer.data() + view.byteOffset + accessor.byteOffset;
  for (std::size_t i = 0; i < count; ++i) {
    const unsigned char* element = base + i * stride;
    for (int c = 0; c < components; ++c) {
      const double v =
          LoadComponent(element + c * component_size, accessor.componentType, accessor.normalized);
      if (!std::isfinite(v)) {
        throw Error(ctx.where, name + ": non-finite value at element " + std::to_string(i));
      }
      values[i * components + c] = v;
    }
  }
  return values;
}

Eigen::Matrix4d LocalMatrix(const Context& ctx, const tinygltf::Node& node, int index) {
  const std::string name = "node " + std::to_string(index);
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16) throw Error(ctx.where, name + ": matrix needs 16 numbers");
    Eigen::Matrix4d m;
    for (int i = 0; i < 16; ++i)
      m(i % 4, i / 4) = node.matrix[i];  // glTF matrices are column-major
    return m;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (!node.translation.empty()) {
    if (node.translation.size() != 3)
      throw Error(ctx.where, name + ": translation needs 3 numbers");
    t.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
  }
  if (!node.rotation.empty()) {
    if (node.rotation.size() != 4)
      throw Error(ctx.where, name + ": rotation needs 4 numbers (x, y, z, w)");
    Eigen::Quaterniond q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    if (!(q.norm() > 0.0)) throw Error(ctx.where, name + ": rotation quaternion has zero length");
    t.rotate(q.normalized());
  }
  if (!node.scale.empty()) {
    if (node.scale.size() != 3) throw Error(ctx.where, name + ": scale needs 3 numbers");
    t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
  }
  return t.matrix();
}

double NumberOr(const tinygltf::Value& object, const char* key, double fallback) {
  if (!object.IsObject() || !object.Has(key)) return fallback;
  const tinygltf::Value& v = object.Get(key);
  return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
}

const tinygltf::Value* Extension(const tinygltf::Material& material, const char* name) {
  const auto it = material.extensions.find(name);
  return it == material.extensions.end() || !it->second.IsObject() ? nullptr : &it->second;
}

cv::Mat DecodedTexture(const tinygltf::Model& model, const tinygltf::Material& material) {
  const int texture = material.pbrMetallicRoughness.baseColorTexture.index;
  if (texture < 0 || texture >= static_cast<int>(model.textures.size())) return {};
  const int source = model.textures[texture].source;
  if (source < 0 || source >= static_cast<int>(model.images.size())) return {};
  const tinygltf::Image& image = model.images[source];
  if (image.width <= 0 || image.height <= 0 || image.component < 1 || image.component > 4)
    return {};
  const int bytes = image.bits == 16 ? 2 : 1;
  if (image.bits != 8 && image.bits != 16) return {};
  const std::size_t expected =
      static_cast<std::size_t>(image.width) * image.height * image.component * bytes;
  if (image.image.size() < expected)
    return {};  // not decoded (or undecodable): the material keeps its albedo
  cv::Mat raw(image.height, image.width, CV_MAKETYPE(bytes == 2 ? CV_16U : CV_8U, image.component),
              const_cast<unsigned char*>(image.image.data()));
  cv::Mat eight_bit;
  if (bytes == 2) {
    raw.convertTo(eight_bit, CV_MAKETYPE(CV_8U, image.component), 1.0 / 257.0);
  } else {
    eight_bit = raw.clone();
  }
  cv::Mat bgr;
  switch (image.component) {
    case 1:
      cv::cvtColor(eight_bit, bgr, cv::COLOR_GRAY2BGR);
      break;
    case 2: {
      cv::Mat gray;
      cv::extractChannel(eight_bit, gray, 0);  // grey + alpha: the alpha is not a colour
      cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
      break;
    }
    case 3:
      cv::cvtColor(eight_bit, bgr, cv::COLOR_RGB2BGR);
      break;
    default:
      cv::cvtColor(eight_bit, bgr, cv::COLOR_RGBA2BGR);
      break;
  }
  return bgr;
}

Material ConvertMaterial(const Context& ctx, int index) {
  const tinygltf::Material& gm = ctx.model->materials[index];
  Material m;
  m.name = gm.name.empty() ? "material_" + std::to_string(index) : gm.name;
  const std::vector<double>& base = gm.pbrMetallicRoughness.baseColorFactor;
  if (base.size() >= 3)
    m.albedo = Eigen::Vector3d(base[0], base[1], base[2]).cwiseMax(0.0).cwiseMin(1.0);
  const double metallic = gm.pbrMetallicRoughness.metallicFactor;
  const double roughness = std::clamp(gm.pbrMetallicRoughness.roughnessFactor, 0.0, 1.0);
  // A Fresnel F0 of 0.04 for dielectrics, rising to 1 for metals; the usual roughness -> Phong
  // exponent mapping s = 2 / alpha^2 - 2 with alpha = roughness^2 (Karis 2013, "Real Shading in
  // UE4").
  m.specular = 0.04 + 0.96 * std::clamp(metallic, 0.0, 1.0);
  const double alpha = std::max(roughness * roughness, 1e-3);
  m.shininess = std::clamp(2.0 / (alpha * alpha) - 2.0, 1.0, 1e4);
  if (metallic > 0.5) m.kind = SurfaceKind::kSpecular;
  // The IR albedo is unknown to glTF; the luminance of the base colour is the nearest guess.
  m.ir_albedo = 0.2126 * m.albedo.x() + 0.7152 * m.albedo.y() + 0.0722 * m.albedo.z();

  m.ior_visible = 1.5;  // the glTF default when KHR_materials_ior is absent
  if (const tinygltf::Value* ior = Extension(gm, kIorExtension))
    m.ior_visible = NumberOr(*ior, "ior", 1.5);
  m.ior_ir = m.ior_visible * kIrOverVisibleIor;
  if (const tinygltf::Value* transmission = Extension(gm, kTransmissionExtension)) {
    if (NumberOr(*transmission, "transmissionFactor", 0.0) > 0.5) m.kind = SurfaceKind::kDielectric;
  }
  if (const tinygltf::Value* volume = Extension(gm, kVolumeExtension)) {
    const double distance =
        NumberOr(*volume, "attenuationDistance", std::numeric_limits<double>::infinity());
    Eigen::Vector3d color = Eigen::Vector3d::Ones();
    if (volume->Has("attenuationColor")) {
      const tinygltf::Value& c = volume->Get("attenuationColor");
      if (c.IsArray() && c.ArrayLen() == 3) {
        for (int k = 0; k < 3; ++k) {
          if (c.Get(k).IsNumber()) color[k] = c.Get(k).GetNumberAsDouble();
        }
      }
    }
    if (distance > 0.0 && std::isfinite(distance)) {
      // Beer-Lambert: transmittance c after the distance d gives sigma = -ln(c) / d
      // (KHR_materials_volume).
      for (int k = 0; k < 3; ++k)
        m.absorption_per_m[k] = -std::log(std::clamp(color[k], 1e-12, 1.0)) / distance;
    }
    // The red channel is the nearest to the 830-850 nm band of the depth sensor.
    m.ir_absorption_per_m = m.absorption_per_m.x();
  }
  if (gm.extras.IsObject() && gm.extras.Has(kExtrasKey)) {
    const tinygltf::Value& extras = gm.extras.Get(kExtrasKey);
    m.ir_albedo = NumberOr(extras, "ir_albedo", m.ir_albedo);
    m.specular = NumberOr(extras, "specular", m.specular);
    m.shininess = NumberOr(extras, "shininess", m.shininess);
    m.ior_ir = NumberOr(extras, "ior_ir", m.ior_ir);
    m.ir_absorption_per_m = NumberOr(extras, "ir_absorption_per_m", m.ir_absorption_per_m);
  }
  m.texture = DecodedTexture(*ctx.model, gm);
  return m;
}

class SceneFlattener {
 public:
  // The deepest node tree accepted: far beyond any modelling tool's hierarchy, and well within the
  // stack (Visit recurses once per level; 10,000 levels overflowed it).
  static constexpr std::size_t kMaxNodeDepth = 256;

  SceneFlattener(const Context& ctx, ObjectModel& out) : ctx_(ctx), out_(out) {}

  void Visit(int node_index, const Eigen::Matrix4d& parent, std::vector<int>& path) {
    const tinygltf::Model& model = *ctx_.model;
    if (node_index < 0 || node_index >= static_cast<int>(model.nodes.size())) {
      throw Error(ctx_.where, "node index " + std::to_string(node_index) +
                                  " out of range (the file has " +
                                  std::to_string(model.nodes.size()) + " nodes)");
    }
    if (std::find(path.begin(), path.end(), node_index) != path.end()) {
      throw Error(ctx_.where, "node " + std::to_string(node_index) +
                                  " is its own ancestor (cycle in the node tree)");
    }
    if (path.size() >= kMaxNodeDepth) {
      throw Error(ctx_.where, "node " + std::to_string(node_index) + " is nested deeper than " +
                                  std::to_string(kMaxNodeDepth) +
                                  " levels (the limit of glassbench's node tree)");
    }
    const tinygltf::Node& node = model.nodes[node_index];
    const Eigen::Matrix4d world = parent * LocalMatrix(ctx_, node, node_index);
    if (node.mesh >= 0) {
      if (node.mesh >= static_cast<int>(model.meshes.size())) {
        throw Error(ctx_.where, "node " + std::to_string(node_index) + ": mesh " +
                                    std::to_string(node.mesh) + " out of range");
      }
      AddMesh(node.mesh, world);
    }
    path.push_back(node_index);
    for (int child : node.children) Visit(child, world, path);
    path.pop_back();
  }

  // The primitives of mesh `mesh_index` (in range), transformed by `world`, as one more instance.
  void AddMesh(int mesh_index, const Eigen::Matrix4d& world) {
    ++instance_;
    const tinygltf::Mesh& mesh = ctx_.model->meshes[mesh_index];
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      AddPrimitive(mesh.primitives[p], mesh_index, static_cast<int>(p), world);
    }
  }

  // Called once all nodes are visited: fills or drops the per-vertex attributes some primitives
  // lacked.
  void Finish() {
    TriangleMesh& mesh = out_.mesh;
    if (!all_have_normals_) mesh.normals.clear();
    if (!any_has_uvs_) mesh.uvs.clear();
    std::vector<Material> materials;
    std::map<int, int> remap;  // glTF material (or -1) -> index in `materials`, in glTF order
    for (const auto& [gltf_index, unused] : used_materials_) {
      remap[gltf_index] = static_cast<int>(materials.size());
      materials.push_back(gltf_index < 0 ? Material{} : ConvertMaterial(ctx_, gltf_index));
    }
    if (materials.empty()) materials.push_back(Material{});
    for (std::int32_t& m : mesh.face_materials) m = remap.at(m);
    out_.materials = std::move(materials);
  }

 private:
  void AddPrimitive(const tinygltf::Primitive& primitive, int mesh_index, int primitive_index,
                    const Eigen::Matrix4d& world) {
    const tinygltf::Model& model = *ctx_.model;
    const std::string name =
        "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(primitive_index);
    const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES) {
      throw Error(ctx_.where, name + ": mode " + ModeName(mode) + " (" + std::to_string(mode) +
                                  ") is not supported; only TRIANGLES");
    }
    const auto position_it = primitive.attributes.find("POSITION");
    if (position_it == primitive.attributes.end())
      throw Error(ctx_.where, name + ": missing POSITION attribute");
    const auto normal_it = primitive.attributes.find("NORMAL");
    const auto uv_it = primitive.attributes.find("TEXCOORD_0");
    const int normal_accessor = normal_it == primitive.attributes.end() ? -1 : normal_it->second;
    const int uv_accessor = uv_it == primitive.attributes.end() ? -1 : uv_it->second;
    if (primitive.material >= static_cast<int>(model.materials.size())) {
      throw Error(ctx_.where,
                  name + ": material " + std::to_string(primitive.material) + " out of range");
    }
    const int material = primitive.material < 0 ? -1 : primitive.material;

    TriangleMesh& mesh = out_.mesh;
    // Primitives of one node that share their vertex accessors (one per material, as WriteGltf
    // writes them) share their vertices too, so that a written mesh reads back with the same vertex
    // list.
    const auto key = std::make_tuple(instance_, position_it->second, normal_accessor, uv_accessor);
    std::size_t base = 0;
    std::size_t num_vertices = 0;
    if (const auto cached = vertex_blocks_.find(key); cached != vertex_blocks_.end()) {
      std::tie(base, num_vertices) = cached->second;
    } else {
      const std::vector<double> positions =
          ReadAccessor(ctx_, position_it->second, 3, name + " POSITION");
      num_vertices = positions.size() / 3;
      if (mesh.vertices.size() + num_vertices >
          static_cast<std::size_t>(std::numeric_limits<int>::max())) {
        throw Error(ctx_.where, name + ": too many vertices");
      }
      base = mesh.vertices.size();
      const Eigen::Matrix3d linear = world.topLeftCorner<3, 3>();
      const Eigen::Vector3d translation = world.topRightCorner<3, 1>();
      for (std::size_t i = 0; i < num_vertices; ++i) {
        const Eigen::Vector3d p(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
        mesh.vertices.push_back(linear * p + translation);
      }
      if (normal_accessor >= 0) {
        const std::vector<double> normals =
            ReadAccessor(ctx_, normal_accessor, 3, name + " NORMAL");
        if (normals.size() != positions.size()) {
          throw Error(ctx_.where, name + ": NORMAL has " + std::to_string(normals.size() / 3) +
                                      " elements, POSITION " + std::to_string(num_vertices));
        }
        // Normals are covectors: they transform by the inverse transpose so that they stay
        // perpendicular to the surface under non-uniform scale.
        const Eigen::Matrix3d normal_matrix = linear.inverse().transpose();
        mesh.normals.resize(base);  // pads with nothing when earlier primitives had normals
        for (std::size_t i = 0; i < num_vertices; ++i) {
          Eigen::Vector3d n = normal_matrix * Eigen::Vector3d(normals[3 * i], normals[3 * i + 1],
                                                              normals[3 * i + 2]);
          const double length = n.norm();
          mesh.normals.push_back(length > 0.0 ? Eigen::Vector3d(n / length)
                                              : Eigen::Vector3d::UnitZ());
        }
      } else {
        all_have_normals_ = false;
      }
      mesh.uvs.resize(base, Eigen::Vector2f::Zero());  // earlier primitives without uvs get (0, 0)
      if (uv_accessor >= 0) {
        const std::vector<double> uvs = ReadAccessor(ctx_, uv_accessor, 2, name + " TEXCOORD_0");
        if (uvs.size() / 2 != num_vertices) {
          throw Error(ctx_.where, name + ": TEXCOORD_0 has " + std::to_string(uvs.size() / 2) +
                                      " elements, POSITION " + std::to_string(num_vertices));
        }
        for (std::size_t i = 0; i < num_vertices; ++i) {
          mesh.uvs.emplace_back(static_cast<float>(uvs[2 * i]), static_cast<float>(uvs[2 * i + 1]));
        }
        any_has_uvs_ = true;
      } else {
        mesh.uvs.resize(base + num_vertices, Eigen::Vector2f::Zero());
      }
      vertex_blocks_[key] = {base, num_vertices};
    }

    std::vector<double> indices;
    if (primitive.indices >= 0) {
      indices = ReadAccessor(ctx_, primitive.indices, 1, name + " indices");
      // glTF allows only unsigned integer indices; a float index would silently truncate.
      const int type = model.accessors[primitive.indices].componentType;
      if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
          type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
          type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
        throw Error(ctx_.where, name + " indices (accessor " + std::to_string(primitive.indices) +
                                    "): component type " + std::to_string(type) +
                                    " is not an unsigned integer");
      }
    } else {
      indices.resize(num_vertices);
      for (std::size_t i = 0; i < num_vertices; ++i) indices[i] = static_cast<double>(i);
    }
    if (indices.size() % 3 != 0) {
      throw Error(ctx_.where,
                  name + ": " + std::to_string(indices.size()) + " indices, not a multiple of 3");
    }
    // A mirroring transform turns counter-clockwise triangles clockwise; swapping two corners
    // restores the outward normal (b - a) x (c - a).
    const bool mirrored = world.topLeftCorner<3, 3>().determinant() < 0.0;
    for (std::size_t f = 0; f < indices.size() / 3; ++f) {
      Eigen::Vector3i face;
      for (int k = 0; k < 3; ++k) {
        const double index = indices[3 * f + k];
        if (!(index >= 0 && index < static_cast<double>(num_vertices))) {
          throw Error(ctx_.where, name + ": index " +
                                      std::to_string(static_cast<long long>(index)) +
                                      " of triangle " + std::to_string(f) + " out of range [0, " +
                                      std::to_string(num_vertices) + ")");
        }
        face[k] = static_cast<int>(base + static_cast<std::size_t>(index));
      }
      if (mirrored) std::swap(face[1], face[2]);
      mesh.faces.push_back(face);
      mesh.face_materials.push_back(material);
    }
    used_materials_[material] = true;
  }

  const Context& ctx_;
  ObjectModel& out_;
  int instance_ = 0;  // counts visited nodes with a mesh
  std::map<std::tuple<int, int, int, int>, std::pair<std::size_t, std::size_t>> vertex_blocks_;
  std::map<int, bool> used_materials_;
  bool all_have_normals_ = true;
  bool any_has_uvs_ = false;
};

// ---- Writing ----

// Appends raw bytes to the single buffer, 4-byte aligned as glTF requires for float and uint
// accessors.
int AddView(tinygltf::Model& model, const void* data, std::size_t size, int target) {
  std::vector<unsigned char>& buffer = model.buffers[0].data;
  while (buffer.size() % 4 != 0) buffer.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = buffer.size();
  view.byteLength = size;
  view.target = target;
  const auto* bytes = static_cast<const unsigned char*>(data);
  buffer.insert(buffer.end(), bytes, bytes + size);
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size()) - 1;
}

int AddAccessor(tinygltf::Model& model, int view, int component_type, std::size_t count, int type) {
  tinygltf::Accessor accessor;
  accessor.bufferView = view;
  accessor.componentType = component_type;
  accessor.count = count;
  accessor.type = type;
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size()) - 1;
}

tinygltf::Value Number(double v) { return tinygltf::Value(v); }

tinygltf::Material ToGltfMaterial(const std::string& where, const Material& m, double thickness_m,
                                  const Eigen::Vector3d& emission, tinygltf::Model& model) {
  tinygltf::Material gm;
  gm.name = m.name;
  gm.pbrMetallicRoughness.baseColorFactor = {m.albedo.x(), m.albedo.y(), m.albedo.z(), 1.0};
  gm.pbrMetallicRoughness.metallicFactor = m.kind == SurfaceKind::kSpecular ? 1.0 : 0.0;
  // Inverse of the reader's mapping s = 2 / alpha^2 - 2, alpha = roughness^2. glassbench's glass
  // is perfectly smooth whatever its (unused) Phong exponent: roughness 0, so that a path tracer
  // renders it as clear glass (the exponent travels in the extras).
  gm.pbrMetallicRoughness.roughnessFactor =
      m.kind == SurfaceKind::kDielectric
          ? 0.0
          : std::sqrt(std::sqrt(2.0 / (std::max(m.shininess, 0.0) + 2.0)));
  const double max_emission = emission.maxCoeff();
  if (max_emission > 0.0) {
    // glTF clamps emissiveFactor to [0, 1]; the strength extension carries the rest.
    gm.emissiveFactor = {emission.x() / max_emission, emission.y() / max_emission,
                         emission.z() / max_emission};
    tinygltf::Value::Object strength;
    strength["emissiveStrength"] = Number(max_emission);
    gm.extensions[kEmissiveStrengthExtension] = tinygltf::Value(strength);
    gm.doubleSided = true;  // glassbench's area lights emit on both sides
  }

  tinygltf::Value::Object ior;
  ior["ior"] = Number(m.ior_visible);
  gm.extensions[kIorExtension] = tinygltf::Value(ior);
  if (m.kind == SurfaceKind::kDielectric) {
    tinygltf::Value::Object transmission;
    transmission["transmissionFactor"] = Number(1.0);
    gm.extensions[kTransmissionExtension] = tinygltf::Value(transmission);
  }
  const double max_absorption = m.absorption_per_m.maxCoeff();
  if (max_absorption > 0.0) {
    // attenuationDistance = 1 / max(sigma) keeps every channel's colour in [1/e, 1], far from
    // underflow.
    const double distance = 1.0 / max_absorption;
    tinygltf::Value::Array color;
    for (int k = 0; k < 3; ++k)
      color.push_back(Number(std::exp(-std::max(m.absorption_per_m[k], 0.0) * distance)));
    tinygltf::Value::Object volume;
    volume["attenuationDistance"] = Number(distance);
    volume["attenuationColor"] = tinygltf::Value(color);
    // A thickness > 0 marks the mesh as a closed volume (not thin-walled); rasterisers use it as a
    // hint only.
    volume["thicknessFactor"] = Number(thickness_m);
    gm.extensions[kVolumeExtension] = tinygltf::Value(volume);
  }
  tinygltf::Value::Object own;
  own["ir_albedo"] = Number(m.ir_albedo);
  own["specular"] = Number(m.specular);
  own["shininess"] = Number(m.shininess);
  own["ior_ir"] = Number(m.ior_ir);
  own["ir_absorption_per_m"] = Number(m.ir_absorption_per_m);
  gm.extras = OwnExtrasValue(own);

  if (!m.texture.empty()) {
    cv::Mat bgr = m.texture;
    if (bgr.depth() != CV_8U) bgr.convertTo(bgr, CV_8U);
    std::vector<uchar> png;
    if (!cv::imencode(".png", bgr, png))
      throw Error(where, "material '" + m.name + "': cannot encode the texture as PNG");
    tinygltf::Image image;
    image.name = m.name;
    image.mimeType = "image/png";
    image.bufferView = AddView(model, png.data(), png.size(), 0);
    model.images.push_back(image);
    tinygltf::Texture texture;
    texture.source = static_cast<int>(model.images.size()) - 1;
    model.textures.push_back(texture);
    gm.pbrMetallicRoughness.baseColorTexture.index = static_cast<int>(model.textures.size()) - 1;
  }
  return gm;
}

}  // namespace

namespace {

// Parses the file into `gltf`; throws Error naming it when it cannot be read or parsed.
void LoadModel(const std::filesystem::path& path, tinygltf::Model* gltf) {
  const std::string where = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(where, "cannot open file (no such file)");
  tinygltf::TinyGLTF loader;
  std::string err;
  std::string warn;
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  bool ok = false;
  try {
    ok = extension == ".glb" ? loader.LoadBinaryFromFile(gltf, &err, &warn, where)
                             : loader.LoadASCIIFromFile(gltf, &err, &warn, where);
  } catch (const std::exception& e) {
    // tinygltf's JSON library throws on some malformed input instead of reporting it.
    throw Error(where, "cannot parse glTF: " + WithoutLibraryTag(e.what()));
  }
  if (!ok) throw Error(where, "cannot parse glTF: " + (err.empty() ? warn : err));
}

// The root nodes of the default scene (or scene 0, or every node that is nobody's child).
std::vector<int> RootNodes(const tinygltf::Model& gltf) {
  std::vector<int> roots;
  if (!gltf.scenes.empty()) {
    const int scene =
        gltf.defaultScene >= 0 && gltf.defaultScene < static_cast<int>(gltf.scenes.size())
            ? gltf.defaultScene
            : 0;
    return gltf.scenes[scene].nodes;
  }
  std::vector<bool> is_child(gltf.nodes.size(), false);
  for (const tinygltf::Node& node : gltf.nodes) {
    for (int child : node.children) {
      if (child >= 0 && child < static_cast<int>(gltf.nodes.size())) is_child[child] = true;
    }
  }
  for (std::size_t i = 0; i < gltf.nodes.size(); ++i) {
    if (!is_child[i]) roots.push_back(static_cast<int>(i));
  }
  return roots;
}

}  // namespace

ObjectModel ReadGltf(const std::filesystem::path& path) {
  const std::string where = path.string();
  tinygltf::Model gltf;
  LoadModel(path, &gltf);
  Context ctx{where, &gltf};
  ObjectModel model;
  model.name = path.stem().string();
  SceneFlattener flattener(ctx, model);
  std::vector<int> path_stack;
  for (int root : RootNodes(gltf)) flattener.Visit(root, Eigen::Matrix4d::Identity(), path_stack);
  flattener.Finish();
  if (model.mesh.faces.empty()) throw Error(where, "the scene holds no triangles");
  model.material_class = ClassifyMaterials(model);
  return model;
}

namespace {

std::string LowerExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

void CheckWritableExtension(const std::string& where, const std::string& extension) {
  if (extension != ".gltf" && extension != ".glb") {
    throw Error(where, "unknown glTF extension (expected .gltf or .glb, got '" + extension + "')");
  }
}

// Appends `model` as one more mesh of `gltf` (its materials after those already there, each with
// `emission`), returning the mesh's index. Throws Error for a model without faces.
int AppendMesh(const std::string& where, const ObjectModel& model, const Eigen::Vector3d& emission,
               tinygltf::Model& gltf) {
  const TriangleMesh& mesh = model.mesh;
  if (mesh.faces.empty()) throw Error(where, "cannot write a point cloud (no faces) as glTF");
  const std::size_t n = mesh.vertices.size();
  GB_CHECK(mesh.normals.empty() || mesh.normals.size() == n);
  GB_CHECK(mesh.uvs.empty() || mesh.uvs.size() == n);
  GB_CHECK(mesh.face_materials.empty() || mesh.face_materials.size() == mesh.faces.size());
  GB_CHECK(!model.materials.empty());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const int m = mesh.MaterialOfFace(f);
    if (m < 0 || m >= static_cast<int>(model.materials.size())) {
      throw Error(where, "face " + std::to_string(f) + " uses material " + std::to_string(m) +
                             " of " + std::to_string(model.materials.size()));
    }
  }
  std::vector<float> positions(3 * n);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) positions[3 * i + k] = static_cast<float>(mesh.vertices[i][k]);
    lo = lo.cwiseMin(mesh.vertices[i]);
    hi = hi.cwiseMax(mesh.vertices[i]);
  }
  std::map<std::string, int> attributes;
  {
    const int view = AddView(gltf, positions.data(), positions.size() * sizeof(float),
                             TINYGLTF_TARGET_ARRAY_BUFFER);
    const int accessor =
        AddAccessor(gltf, view, TINYGLTF_COMPONENT_TYPE_FLOAT, n, TINYGLTF_TYPE_VEC3);
    // glTF requires min and max on POSITION; they must bound the stored float values.
    for (int k = 0; k < 3; ++k) {
      gltf.accessors[accessor].minValues.push_back(static_cast<float>(lo[k]));
      gltf.accessors[accessor].maxValues.push_back(static_cast<float>(hi[k]));
    }
    attributes["POSITION"] = accessor;
  }
  if (!mesh.normals.empty()) {
    std::vector<float> normals(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) normals[3 * i + k] = static_cast<float>(mesh.normals[i][k]);
    }
    const int view =
        AddView(gltf, normals.data(), normals.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
    attributes["NORMAL"] =
        AddAccessor(gltf, view, TINYGLTF_COMPONENT_TYPE_FLOAT, n, TINYGLTF_TYPE_VEC3);
  }
  if (!mesh.uvs.empty()) {
    std::vector<float> uvs(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
      uvs[2 * i] = mesh.uvs[i].x();
      uvs[2 * i + 1] = mesh.uvs[i].y();
    }
    const int view =
        AddView(gltf, uvs.data(), uvs.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
    attributes["TEXCOORD_0"] =
        AddAccessor(gltf, view, TINYGLTF_COMPONENT_TYPE_FLOAT, n, TINYGLTF_TYPE_VEC2);
  }

  const double thickness_m = std::max((hi - lo).minCoeff(), 1e-3);
  const int first_material = static_cast<int>(gltf.materials.size());
  for (const Material& material : model.materials)
    gltf.materials.push_back(ToGltfMaterial(where, material, thickness_m, emission, gltf));

  // One primitive per run of faces with the same material: glTF binds one material per primitive,
  // and runs (rather than one primitive per material) keep the face order, so a model reads back
  // face for face.
  tinygltf::Mesh gltf_mesh;
  gltf_mesh.name = model.name;
  std::size_t run_start = 0;
  while (run_start < mesh.faces.size()) {
    const int material = mesh.MaterialOfFace(run_start);
    std::size_t run_end = run_start + 1;
    while (run_end < mesh.faces.size() && mesh.MaterialOfFace(run_end) == material) ++run_end;
    std::vector<std::uint32_t> indices;
    indices.reserve(3 * (run_end - run_start));
    for (std::size_t f = run_start; f < run_end; ++f) {
      for (int k = 0; k < 3; ++k) {
        const int index = mesh.faces[f][k];
        GB_CHECK_MSG(index >= 0 && static_cast<std::size_t>(index) < n,
                     "face " << f << " index " << index);
        indices.push_back(static_cast<std::uint32_t>(index));
      }
    }
    const int view = AddView(gltf, indices.data(), indices.size() * sizeof(std::uint32_t),
                             TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    tinygltf::Primitive primitive;
    primitive.attributes = attributes;
    primitive.indices = AddAccessor(gltf, view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                    indices.size(), TINYGLTF_TYPE_SCALAR);
    primitive.material = first_material + material;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    gltf_mesh.primitives.push_back(primitive);
    run_start = run_end;
  }
  gltf.meshes.push_back(gltf_mesh);
  return static_cast<int>(gltf.meshes.size()) - 1;
}

// The extensions the materials use, then the bytes through WriteFileAtomically.
void Serialize(const std::filesystem::path& path, const std::string& extension,
               tinygltf::Model& gltf) {
  for (const char* name :
       {kIorExtension, kTransmissionExtension, kVolumeExtension, kEmissiveStrengthExtension}) {
    const bool used =
        std::any_of(gltf.materials.begin(), gltf.materials.end(),
                    [name](const tinygltf::Material& m) { return m.extensions.count(name) > 0; });
    if (used) gltf.extensionsUsed.push_back(name);
  }
  tinygltf::TinyGLTF writer;
  std::ostringstream stream;
  const bool binary = extension == ".glb";
  // WriteGltfSceneToStream embeds the buffer (base64 in .gltf, the BIN chunk in .glb); the bytes
  // then go through WriteFileAtomically like every other output.
  if (!writer.WriteGltfSceneToStream(&gltf, stream, /*prettyPrint=*/!binary,
                                     /*writeBinary=*/binary)) {
    throw Error(path.string(), "tinygltf cannot serialise the model");
  }
  WriteFileAtomically(path, stream.str());
}

// A glTF 2.0 model of glassbench's with one (empty) buffer for the meshes.
tinygltf::Model EmptyGltf() {
  tinygltf::Model gltf;
  gltf.asset.version = "2.0";
  gltf.asset.generator = "glassbench";
  gltf.buffers.emplace_back();
  return gltf;
}

}  // namespace

void WriteGltf(const std::filesystem::path& path, const ObjectModel& model) {
  const std::string where = path.string();
  const std::string extension = LowerExtension(path);
  CheckWritableExtension(where, extension);
  tinygltf::Model gltf = EmptyGltf();
  AppendMesh(where, model, Eigen::Vector3d::Zero(), gltf);
  tinygltf::Node node;
  node.mesh = 0;
  node.name = model.name;
  gltf.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  gltf.scenes.push_back(scene);
  gltf.defaultScene = 0;
  Serialize(path, extension, gltf);
}

Rigid3d GltfFromZUp() {
  Eigen::Matrix3d r;
  r << 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0;
  return Rigid3d(r, Eigen::Vector3d::Zero());
}

namespace {

// The OpenCV camera axes (x right, y down, z forward) in glTF's camera node axes (looking along
// -z, +y up), and back: diag(1, -1, -1), its own inverse.
const Eigen::Matrix3d& GltfCameraFromCv() {
  static const Eigen::Matrix3d m = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return m;
}

void SetPlacement(const Rigid3d& pose, tinygltf::Node* node) {
  const Eigen::Quaterniond q(pose.rotation);
  node->rotation = {q.x(), q.y(), q.z(), q.w()};
  node->translation = {pose.translation.x(), pose.translation.y(), pose.translation.z()};
}

tinygltf::Value Vector(const Eigen::Vector3d& v) {
  return tinygltf::Value(tinygltf::Value::Array{Number(v.x()), Number(v.y()), Number(v.z())});
}

Eigen::Vector3d VectorOr(const tinygltf::Value& object, const char* key,
                         const Eigen::Vector3d& fallback) {
  if (!object.IsObject() || !object.Has(key)) return fallback;
  const tinygltf::Value& v = object.Get(key);
  if (!v.IsArray() || v.ArrayLen() != 3) return fallback;
  Eigen::Vector3d out = fallback;
  for (int k = 0; k < 3; ++k) {
    if (v.Get(k).IsNumber()) out[k] = v.Get(k).GetNumberAsDouble();
  }
  return out;
}

const tinygltf::Value& OwnExtras(const tinygltf::Value& extras) {
  static const tinygltf::Value kNone;
  return extras.IsObject() && extras.Has(kExtrasKey) ? extras.Get(kExtrasKey) : kNone;
}

}  // namespace

void WriteGltfScene(const std::filesystem::path& path, const GltfScene& scene) {
  const std::string where = path.string();
  const std::string extension = LowerExtension(path);
  CheckWritableExtension(where, extension);
  tinygltf::Model gltf = EmptyGltf();
  tinygltf::Node root;
  root.name = "glassbench_world";
  SetPlacement(GltfFromZUp(), &root);
  gltf.nodes.push_back(root);
  std::vector<int> children;
  for (const GltfSceneMesh& mesh : scene.meshes) {
    tinygltf::Node node;
    node.name = mesh.name;
    node.mesh = AppendMesh(where + ": mesh '" + mesh.name + "'", mesh.model, mesh.emission, gltf);
    SetPlacement(mesh.world_from_obj, &node);
    gltf.nodes.push_back(node);
    children.push_back(static_cast<int>(gltf.nodes.size()) - 1);
  }
  if (scene.camera) {
    const CameraIntrinsics& k = scene.camera->intrinsics;
    std::string error;
    if (!k.IsValid(&error)) throw Error(where, "camera: " + error);
    tinygltf::Camera camera;
    camera.name = "camera";
    camera.type = "perspective";
    camera.perspective.yfov = 2.0 * std::atan(0.5 * k.height / k.fy);
    camera.perspective.aspectRatio = static_cast<double>(k.width) / k.height;
    camera.perspective.znear = 0.01;
    camera.perspective.zfar = 100.0;
    tinygltf::Value::Object own;
    own["fx"] = Number(k.fx);
    own["fy"] = Number(k.fy);
    own["cx"] = Number(k.cx);
    own["cy"] = Number(k.cy);
    own["width"] = Number(k.width);
    own["height"] = Number(k.height);
    camera.extras = OwnExtrasValue(own);
    gltf.cameras.push_back(camera);
    tinygltf::Node node;
    node.name = "camera";
    node.camera = 0;
    const Rigid3d& world_from_cam = scene.camera->world_from_cam;
    SetPlacement(Rigid3d(world_from_cam.rotation * GltfCameraFromCv(), world_from_cam.translation),
                 &node);
    gltf.nodes.push_back(node);
    children.push_back(static_cast<int>(gltf.nodes.size()) - 1);
  }
  for (const GltfPointLight& light : scene.point_lights) {
    const double max_intensity = light.intensity.maxCoeff();
    if (!(max_intensity >= 0.0) || !light.intensity.allFinite()) {
      throw Error(where, "point light '" + light.name + "': intensity must be finite and >= 0");
    }
    tinygltf::Light l;
    l.name = light.name;
    l.type = "point";
    l.intensity = kLumensPerWatt * max_intensity;
    const Eigen::Vector3d color = max_intensity > 0.0
                                      ? Eigen::Vector3d(light.intensity / max_intensity)
                                      : Eigen::Vector3d::Ones();
    l.color = {color.x(), color.y(), color.z()};
    gltf.lights.push_back(l);
    tinygltf::Node node;
    node.name = light.name;
    tinygltf::Value::Object reference;
    reference["light"] = tinygltf::Value(static_cast<int>(gltf.lights.size()) - 1);
    node.extensions[kLightsExtension] = tinygltf::Value(reference);
    SetPlacement(Rigid3d(Eigen::Matrix3d::Identity(), light.position), &node);
    gltf.nodes.push_back(node);
    children.push_back(static_cast<int>(gltf.nodes.size()) - 1);
  }
  gltf.nodes[0].children = children;
  tinygltf::Scene out;
  out.name = "glassbench";
  out.nodes = {0};
  tinygltf::Value::Object own;
  own["sky_color"] = Vector(scene.sky_color);
  own["ambient"] = Vector(scene.ambient);
  own["exposure"] = Number(scene.exposure);
  out.extras = OwnExtrasValue(own);
  gltf.scenes.push_back(out);
  gltf.defaultScene = 0;
  Serialize(path, extension, gltf);
}

GltfScene ReadGltfScene(const std::filesystem::path& path) {
  const std::string where = path.string();
  tinygltf::Model gltf;
  LoadModel(path, &gltf);
  Context ctx{where, &gltf};
  GltfScene scene;
  // Depth-first over the default scene's node tree, with each node's world matrix.
  struct Pending {
    int node;
    Eigen::Matrix4d parent;
    std::size_t depth;
  };
  std::vector<Pending> stack;
  const std::vector<int> roots = RootNodes(gltf);
  for (auto it = roots.rbegin(); it != roots.rend(); ++it)
    stack.push_back({*it, Eigen::Matrix4d::Identity(), 0});
  std::size_t visited = 0;
  while (!stack.empty()) {
    const Pending p = stack.back();
    stack.pop_back();
    const std::string name = "node " + std::to_string(p.node);
    if (p.node < 0 || p.node >= static_cast<int>(gltf.nodes.size())) {
      throw Error(where, "node index " + std::to_string(p.node) + " out of range (the file has " +
                             std::to_string(gltf.nodes.size()) + " nodes)");
    }
    // A node tree visits each node once; more visits than nodes means a cycle or shared children.
    if (++visited > gltf.nodes.size() || p.depth >= SceneFlattener::kMaxNodeDepth) {
      throw Error(where, name + ": the node tree has a cycle or is nested too deep");
    }
    const tinygltf::Node& node = gltf.nodes[p.node];
    const Eigen::Matrix4d world = p.parent * LocalMatrix(ctx, node, p.node);
    const Eigen::Matrix3d linear = world.topLeftCorner<3, 3>();
    const bool rigid = (linear.transpose() * linear - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
                       linear.determinant() > 0.0;
    if (node.mesh >= 0) {
      if (node.mesh >= static_cast<int>(gltf.meshes.size())) {
        throw Error(where, name + ": mesh " + std::to_string(node.mesh) + " out of range");
      }
      GltfSceneMesh& mesh = scene.meshes.emplace_back();
      mesh.name = node.name;
      mesh.model.name = node.name;
      // A rigid placement stays the node's; any other transform is baked into the vertices.
      SceneFlattener flattener(ctx, mesh.model);
      flattener.AddMesh(node.mesh, rigid ? Eigen::Matrix4d::Identity() : world);
      flattener.Finish();
      mesh.model.material_class = ClassifyMaterials(mesh.model);
      if (rigid) mesh.world_from_obj = Rigid3d(linear, world.topRightCorner<3, 1>());
      for (const tinygltf::Primitive& primitive : gltf.meshes[node.mesh].primitives) {
        if (primitive.material < 0) continue;
        const tinygltf::Material& m = gltf.materials[primitive.material];
        if (m.emissiveFactor.size() != 3) continue;
        double strength = 1.0;
        if (const tinygltf::Value* e = Extension(m, kEmissiveStrengthExtension))
          strength = NumberOr(*e, "emissiveStrength", 1.0);
        const Eigen::Vector3d emission =
            strength *
            Eigen::Vector3d(m.emissiveFactor[0], m.emissiveFactor[1], m.emissiveFactor[2]);
        if (emission.maxCoeff() > 0.0) mesh.emission = emission;
      }
    }
    if (node.camera >= 0 && !scene.camera) {
      if (node.camera >= static_cast<int>(gltf.cameras.size())) {
        throw Error(where, name + ": camera " + std::to_string(node.camera) + " out of range");
      }
      const tinygltf::Camera& c = gltf.cameras[node.camera];
      if (c.type != "perspective") {
        throw Error(where, name + ": camera type '" + c.type + "' (expected perspective)");
      }
      if (!rigid) throw Error(where, name + ": a camera node's transform must be rigid");
      GltfCamera camera;
      camera.yfov = c.perspective.yfov;
      camera.aspect_ratio = c.perspective.aspectRatio;
      camera.world_from_cam =
          Rigid3d(linear * GltfCameraFromCv(), Eigen::Vector3d(world.topRightCorner<3, 1>()));
      const tinygltf::Value& own = OwnExtras(c.extras);
      CameraIntrinsics& k = camera.intrinsics;
      k.width = static_cast<int>(NumberOr(own, "width", 0.0));
      k.height = static_cast<int>(NumberOr(own, "height", 0.0));
      k.fy = NumberOr(own, "fy", k.height > 0 ? 0.5 * k.height / std::tan(0.5 * camera.yfov) : 0.0);
      k.fx = NumberOr(own, "fx", k.fy);
      k.cx = NumberOr(own, "cx", 0.5 * k.width - 0.5);
      k.cy = NumberOr(own, "cy", 0.5 * k.height - 0.5);
      scene.camera = camera;
    }
    if (const auto it = node.extensions.find(kLightsExtension); it != node.extensions.end()) {
      const int index = static_cast<int>(NumberOr(it->second, "light", -1.0));
      if (index < 0 || index >= static_cast<int>(gltf.lights.size())) {
        throw Error(where, name + ": KHR_lights_punctual light " + std::to_string(index) +
                               " out of range (the file has " + std::to_string(gltf.lights.size()) +
                               " lights)");
      }
      const tinygltf::Light& l = gltf.lights[index];
      if (l.type == "point") {
        GltfPointLight light;
        light.name = l.name;
        light.position = world.topRightCorner<3, 1>();
        Eigen::Vector3d color = Eigen::Vector3d::Ones();
        if (l.color.size() == 3) color = Eigen::Vector3d(l.color[0], l.color[1], l.color[2]);
        light.intensity = l.intensity / kLumensPerWatt * color;
        scene.point_lights.push_back(light);
      }
    }
    for (auto child = node.children.rbegin(); child != node.children.rend(); ++child)
      stack.push_back({*child, world, p.depth + 1});
  }
  if (!gltf.scenes.empty()) {
    const int index =
        gltf.defaultScene >= 0 && gltf.defaultScene < static_cast<int>(gltf.scenes.size())
            ? gltf.defaultScene
            : 0;
    const tinygltf::Value& own = OwnExtras(gltf.scenes[index].extras);
    scene.sky_color = VectorOr(own, "sky_color", scene.sky_color);
    scene.ambient = VectorOr(own, "ambient", scene.ambient);
    scene.exposure = NumberOr(own, "exposure", scene.exposure);
  }
  return scene;
}

}  // namespace glassbench::datasets
