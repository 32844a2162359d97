#include "render_gltf.hpp"

#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>
#include <limits>

namespace render {
namespace {

// Appends raw bytes to buffer 0 as a new buffer view (4-byte aligned); returns its index.
int add_view(tinygltf::Model& model, const void* data, size_t bytes, int target) {
  std::vector<unsigned char>& buffer = model.buffers[0].data;
  while (buffer.size() % 4) buffer.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = buffer.size();
  view.byteLength = bytes;
  view.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  buffer.insert(buffer.end(), p, p + bytes);
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size() - 1);
}

int add_vec3(tinygltf::Model& model, const std::vector<Eigen::Vector3f>& v, bool bounds) {
  std::vector<float> flat;
  flat.reserve(v.size() * 3);
  for (const auto& x : v) flat.insert(flat.end(), {x.x(), x.y(), x.z()});
  tinygltf::Accessor a;
  a.bufferView = add_view(model, flat.data(), flat.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
  a.byteOffset = 0;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.count = v.size();
  a.type = TINYGLTF_TYPE_VEC3;
  if (bounds) {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
    for (const auto& x : v) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
    a.minValues = {lo.x(), lo.y(), lo.z()};
    a.maxValues = {hi.x(), hi.y(), hi.z()};
  }
  model.accessors.push_back(a);
  return static_cast<int>(model.accessors.size() - 1);
}

int add_indices(tinygltf::Model& model, const std::vector<unsigned>& indices) {
  tinygltf::Accessor a;
  a.bufferView = add_view(model, indices.data(), indices.size() * sizeof(unsigned), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  a.byteOffset = 0;
  a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  a.count = indices.size();
  a.type = TINYGLTF_TYPE_SCALAR;
  model.accessors.push_back(a);
  return static_cast<int>(model.accessors.size() - 1);
}

int add_material(tinygltf::Model& model, const std::string& name, const Eigen::Vector3f& color, double roughness) {
  tinygltf::Material m;
  m.name = name;
  m.pbrMetallicRoughness.baseColorFactor = {color.x(), color.y(), color.z(), 1.0};
  m.pbrMetallicRoughness.metallicFactor = 0.0;
  m.pbrMetallicRoughness.roughnessFactor = roughness;
  model.materials.push_back(m);
  return static_cast<int>(model.materials.size() - 1);
}

tinygltf::Primitive primitive(tinygltf::Model& model, const std::vector<Eigen::Vector3f>& p, const std::vector<Eigen::Vector3f>& n,
                              const std::vector<unsigned>& indices, int material) {
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = add_vec3(model, p, true);
  prim.attributes["NORMAL"] = add_vec3(model, n, false);
  prim.indices = add_indices(model, indices);
  prim.material = material;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  return prim;
}

}  // namespace

bool write_gltf(const std::string& path, const std::vector<Instance>& scene, double floor_half_size, std::string* error) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "fracture drop_benchmark --render";
  model.buffers.resize(1);
  const Eigen::Vector3f outer = scene.empty() ? Eigen::Vector3f(0.85f, 0.88f, 0.92f) : scene.front().outer_color;
  const Eigen::Vector3f crack = scene.empty() ? Eigen::Vector3f(0.95f, 0.42f, 0.10f) : scene.front().crack_color;
  const int outer_material = add_material(model, "outer", outer, 0.25);
  const int crack_material = add_material(model, "crack", crack, 0.8);
  const int floor_material = add_material(model, "floor", Eigen::Vector3f(0.6f, 0.6f, 0.58f), 0.9);

  tinygltf::Node root;
  root.name = "z up";
  root.rotation = {-0.70710678118654752, 0.0, 0.0, 0.70710678118654752};  // z up -> y up
  std::vector<tinygltf::Node> children;

  for (size_t i = 0; i < scene.size(); ++i) {
    const Mesh& m = *scene[i].mesh;
    tinygltf::Mesh mesh;
    mesh.name = "piece " + std::to_string(i);
    // Outer: the vertices its faces use, with the smooth outer normals.
    std::vector<int> remap(m.positions.size(), -1);
    std::vector<Eigen::Vector3f> op, on, cp, cn;
    std::vector<unsigned> oi, ci;
    for (size_t f = 0; f < m.faces.size(); ++f) {
      if (m.crack[f]) {
        const Eigen::Vector3f& a = m.positions[static_cast<size_t>(m.faces[f][0])];
        const Eigen::Vector3f& b = m.positions[static_cast<size_t>(m.faces[f][1])];
        const Eigen::Vector3f& c = m.positions[static_cast<size_t>(m.faces[f][2])];
        Eigen::Vector3f n = (b - a).cross(c - a);
        n = n.norm() > 0 ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::UnitZ();
        for (const Eigen::Vector3f* v : {&a, &b, &c}) {
          ci.push_back(static_cast<unsigned>(cp.size()));
          cp.push_back(*v);
          cn.push_back(n);
        }
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        const int v = m.faces[f][k];
        if (remap[static_cast<size_t>(v)] < 0) {
          remap[static_cast<size_t>(v)] = static_cast<int>(op.size());
          op.push_back(m.positions[static_cast<size_t>(v)]);
          on.push_back(m.outer_normals[static_cast<size_t>(v)]);
        }
        oi.push_back(static_cast<unsigned>(remap[static_cast<size_t>(v)]));
      }
    }
    if (!oi.empty()) mesh.primitives.push_back(primitive(model, op, on, oi, outer_material));
    if (!ci.empty()) mesh.primitives.push_back(primitive(model, cp, cn, ci, crack_material));
    if (mesh.primitives.empty()) continue;
    model.meshes.push_back(mesh);
    tinygltf::Node node;
    node.name = mesh.name;
    node.mesh = static_cast<int>(model.meshes.size() - 1);
    const Eigen::Quaterniond q(scene[i].world_from_mesh.linear());
    const Eigen::Vector3d t = scene[i].world_from_mesh.translation();
    node.rotation = {q.x(), q.y(), q.z(), q.w()};
    node.translation = {t.x(), t.y(), t.z()};
    children.push_back(node);
  }

  if (floor_half_size > 0) {
    const float h = static_cast<float>(floor_half_size);
    tinygltf::Mesh floor;
    floor.name = "floor";
    floor.primitives.push_back(primitive(model, {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}},
                                         std::vector<Eigen::Vector3f>(4, Eigen::Vector3f::UnitZ()), {0, 1, 2, 0, 2, 3}, floor_material));
    model.meshes.push_back(floor);
    tinygltf::Node node;
    node.name = "floor";
    node.mesh = static_cast<int>(model.meshes.size() - 1);
    children.push_back(node);
  }

  model.nodes.push_back(root);
  for (auto& child : children) {
    model.nodes.push_back(child);
    model.nodes[0].children.push_back(static_cast<int>(model.nodes.size() - 1));
  }
  tinygltf::Scene s;
  s.name = "fracture";
  s.nodes = {0};
  model.scenes.push_back(s);
  model.defaultScene = 0;

  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&model, path, true, true, false, true)) {
    if (error) *error = "cannot write '" + path + "'";
    return false;
  }
  return true;
}

}  // namespace render
