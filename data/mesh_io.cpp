#include "data/mesh_io.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <span>

#include "core/errors.h"
#include "core/finite.h"
#include "data/deformation.h"
#include "data/mesh_precheck.h"

namespace sixpack::data {

namespace fs = std::filesystem;

namespace {

struct MaterialInfo {
  Eigen::Vector3f diffuse = Eigen::Vector3f::Ones();
  std::string texture_key;  // names the texture ("" = none); equal keys share one image
  cv::Mat texture;          // RGB, empty when there is none or it could not be read
};

// One mesh of the scene placed by its node's accumulated transform.
struct Part {
  const aiMesh* mesh;
  Eigen::Matrix4f transform;
};

cv::Mat decode_embedded(const aiTexture& t) {
  cv::Mat image;
  if (t.mHeight == 0) {  // compressed file bytes (PNG, JPEG), mWidth of them
    const cv::Mat bytes(1, static_cast<int>(t.mWidth), CV_8UC1, t.pcData);
    image = cv::imdecode(bytes, cv::IMREAD_COLOR);
  } else {  // raw aiTexel = b, g, r, a
    const cv::Mat bgra(static_cast<int>(t.mHeight), static_cast<int>(t.mWidth), CV_8UC4, t.pcData);
    cv::cvtColor(bgra, image, cv::COLOR_BGRA2BGR);
  }
  return image;
}

cv::Mat read_texture(const aiScene& scene, const std::string& model_path, const std::string& name) {
  cv::Mat bgr;
  std::string where;
  if (const aiTexture* embedded = scene.GetEmbeddedTexture(name.c_str())) {
    bgr = decode_embedded(*embedded);
    where = "embedded";
  } else {
    std::string file = name;
    std::replace(file.begin(), file.end(), '\\', '/');  // MTLs written on Windows
    const fs::path resolved = fs::path(model_path).parent_path() / file;
    if (fs::is_regular_file(resolved)) bgr = cv::imread(resolved.string(), cv::IMREAD_COLOR);
    where = resolved.string();
  }
  if (bgr.empty()) {
    spdlog::warn("{}: texture '{}' ({}) cannot be read; using the material colour", model_path,
                 name, where);
    return {};
  }
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

MaterialInfo read_material(const aiScene& scene, const aiMaterial& material,
                           const std::string& model_path, bool with_texture) {
  MaterialInfo info;
  aiColor4D color;
  if (material.Get(AI_MATKEY_COLOR_DIFFUSE, color) == AI_SUCCESS ||
      material.Get(AI_MATKEY_BASE_COLOR, color) == AI_SUCCESS) {
    info.diffuse = Eigen::Vector3f(color.r, color.g, color.b).cwiseMax(0.f).cwiseMin(1.f);
  }
  aiString name;
  if (with_texture && (material.GetTexture(aiTextureType_DIFFUSE, 0, &name) == AI_SUCCESS ||
                       material.GetTexture(aiTextureType_BASE_COLOR, 0, &name) == AI_SUCCESS)) {
    info.texture_key = name.C_Str();
    info.texture = read_texture(scene, model_path, info.texture_key);
  }
  return info;
}

Eigen::Matrix4f to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4f out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return out;
}

void collect_parts(const aiScene& scene, const aiNode& node, const Eigen::Matrix4f& parent,
                   std::vector<Part>& parts) {
  const Eigen::Matrix4f transform = parent * to_eigen(node.mTransformation);
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    parts.push_back({scene.mMeshes[node.mMeshes[i]], transform});
  }
  for (unsigned i = 0; i < node.mNumChildren; ++i) {
    collect_parts(scene, *node.mChildren[i], transform, parts);
  }
}

// Nearest texel with wrap-around (ShapeNet uvs often leave [0, 1]).
Eigen::Vector3f sample_texture(const cv::Mat& rgb, const Eigen::Vector2f& uv) {
  const auto wrap = [](float t, int n) {
    const int i = static_cast<int>(std::floor((t - std::floor(t)) * static_cast<float>(n)));
    return std::clamp(i, 0, n - 1);
  };
  const cv::Vec3b texel = rgb.at<cv::Vec3b>(wrap(uv.y(), rgb.rows), wrap(uv.x(), rgb.cols));
  return Eigen::Vector3f(texel[0], texel[1], texel[2]) / 255.f;
}

// Appends one part; `bake` multiplies its texture into the vertex colours instead of keeping uvs.
void append_part(const Part& part, const MaterialInfo& material, bool keep_uvs, bool bake,
                 core::Mesh& out) {
  const aiMesh& m = *part.mesh;
  const Eigen::Matrix3f linear = part.transform.topLeftCorner<3, 3>();
  const Eigen::Matrix3f normal_matrix = linear.inverse().transpose();
  const bool mirrored = linear.determinant() < 0;  // a mirror flips the winding
  const bool has_uv = m.HasTextureCoords(0);
  const int base = static_cast<int>(out.positions.size());
  for (unsigned i = 0; i < m.mNumVertices; ++i) {
    const aiVector3D& p = m.mVertices[i];
    out.positions.push_back(linear * Eigen::Vector3f(p.x, p.y, p.z) +
                            part.transform.topRightCorner<3, 1>());
    Eigen::Vector3f n = Eigen::Vector3f::UnitY();
    if (m.HasNormals()) {
      const Eigen::Vector3f t =
          normal_matrix * Eigen::Vector3f(m.mNormals[i].x, m.mNormals[i].y, m.mNormals[i].z);
      if (t.allFinite() && t.norm() > 1e-12f) n = t.normalized();
    }
    out.normals.push_back(n);
    Eigen::Vector3f color = material.diffuse;
    if (m.HasVertexColors(0)) {
      const aiColor4D& c = m.mColors[0][i];
      color = Eigen::Vector3f(c.r, c.g, c.b).cwiseMax(0.f).cwiseMin(1.f);
    }
    const Eigen::Vector2f uv =
        has_uv ? Eigen::Vector2f(m.mTextureCoords[0][i].x, m.mTextureCoords[0][i].y)
               : Eigen::Vector2f::Zero();
    if (bake && has_uv && !material.texture.empty()) {
      color = color.cwiseProduct(sample_texture(material.texture, uv));
    }
    out.colors.push_back(color);
    if (keep_uvs) out.uvs.push_back(uv);
  }
  for (unsigned f = 0; f < m.mNumFaces; ++f) {
    const aiFace& face = m.mFaces[f];
    if (face.mNumIndices != 3) continue;  // SortByPType already removed points and lines
    const Eigen::Vector3i t(base + static_cast<int>(face.mIndices[0]),
                            base + static_cast<int>(face.mIndices[1]),
                            base + static_cast<int>(face.mIndices[2]));
    out.triangles.push_back(mirrored ? Eigen::Vector3i(t[0], t[2], t[1]) : t);
  }
}

// Joins vertices with bitwise equal positions across parts (assimp joins only inside a mesh)
// and recomputes smooth normals over the joined surface.
void weld_across_parts(core::Mesh& mesh) {
  const WeldedMesh welded = weld(mesh);
  core::Mesh out;
  out.name = mesh.name;
  out.positions.resize(welded.positions.size());
  out.colors.resize(welded.positions.size());
  for (size_t v = mesh.positions.size(); v-- > 0;) {  // backwards: the first duplicate wins
    out.positions[welded.vertex_map[v]] = mesh.positions[v];
    out.colors[welded.vertex_map[v]] = mesh.colors[v];
  }
  out.triangles = welded.triangles;
  compute_normals(weld(out), out);
  mesh = std::move(out);
}

const aiScene* import_scene(Assimp::Importer& importer, const std::string& path, bool weld) {
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  importer.SetPropertyBool(AI_CONFIG_PP_FD_REMOVE, true);
  // Assimp's area test uses an absolute epsilon (1e-6): in metres that drops every triangle under
  // ~1.4 mm, so only truly degenerate (repeated-index) triangles are removed.
  importer.SetPropertyBool(AI_CONFIG_PP_FD_CHECKAREA, false);
  unsigned flags = aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                   aiProcess_JoinIdenticalVertices | aiProcess_FindDegenerates |
                   aiProcess_SortByPType | aiProcess_FlipUVs | aiProcess_ValidateDataStructure;
  if (weld) {
    importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                                aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                    aiComponent_COLORS | aiComponent_TEXCOORDS);
    flags |= aiProcess_RemoveComponent;
  }
  const aiScene* scene = importer.ReadFile(path, flags);
  core::check(scene != nullptr && scene->mRootNode != nullptr, "{}: assimp cannot load it: {}",
              path, importer.GetErrorString());
  return scene;
}

}  // namespace

core::Mesh load_mesh(const std::string& path, const LoadOptions& options) {
  core::check(fs::is_regular_file(path), "{}: no such mesh file", path);
  precheck_mesh_file(path);
  Assimp::Importer importer;
  const aiScene& scene = *import_scene(importer, path, options.weld);

  std::vector<MaterialInfo> materials;
  for (unsigned i = 0; i < scene.mNumMaterials; ++i) {
    materials.push_back(read_material(scene, *scene.mMaterials[i], path, !options.weld));
  }
  std::vector<Part> parts;
  collect_parts(scene, *scene.mRootNode, Eigen::Matrix4f::Identity(), parts);

  // Keep the texture only when every part shows the same readable one through its uvs.
  const MaterialInfo* shared = nullptr;
  bool single_texture = !parts.empty();
  for (const Part& part : parts) {
    const MaterialInfo& material = materials.at(part.mesh->mMaterialIndex);
    const bool textured = !material.texture.empty() && part.mesh->HasTextureCoords(0);
    if (!textured || (shared != nullptr && shared->texture_key != material.texture_key)) {
      single_texture = false;
    }
    if (textured && shared == nullptr) shared = &material;
  }

  core::Mesh mesh;
  mesh.name = fs::path(path).stem().string();
  for (const Part& part : parts) {
    append_part(part, materials.at(part.mesh->mMaterialIndex), single_texture, !single_texture,
                mesh);
  }
  if (single_texture) mesh.texture = shared->texture;
  if (options.weld) weld_across_parts(mesh);

  core::check(!mesh.triangles.empty(), "{}: the file holds no triangles", path);
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    core::check_all_finite(std::span<const float>(mesh.positions[i].data(), 3),
                           fmt::format("{}: vertex {}", path, i));
  }
  return mesh;
}

namespace {

bool uniform_colors(const core::Mesh& mesh) {
  return std::all_of(mesh.colors.begin(), mesh.colors.end(),
                     [&](const Eigen::Vector3f& c) { return c == mesh.colors.front(); });
}

// Builds a one-mesh, one-material aiScene (the scene owns and frees everything it points to).
void fill_scene(const core::Mesh& mesh, const std::string& texture_file, aiScene& scene) {
  const unsigned n = static_cast<unsigned>(mesh.positions.size());
  auto* m = new aiMesh();
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = n;
  m->mVertices = new aiVector3D[n];
  for (unsigned i = 0; i < n; ++i) {
    const auto& p = mesh.positions[i];
    m->mVertices[i] = aiVector3D(p.x(), p.y(), p.z());
  }
  if (!mesh.normals.empty()) {
    m->mNormals = new aiVector3D[n];
    for (unsigned i = 0; i < n; ++i) {
      const auto& v = mesh.normals[i];
      m->mNormals[i] = aiVector3D(v.x(), v.y(), v.z());
    }
  }
  if (!mesh.uvs.empty()) {
    m->mNumUVComponents[0] = 2;
    m->mTextureCoords[0] = new aiVector3D[n];
    for (unsigned i = 0; i < n; ++i) {  // back to OBJ's v up
      m->mTextureCoords[0][i] = aiVector3D(mesh.uvs[i].x(), 1.f - mesh.uvs[i].y(), 0.f);
    }
  }
  const bool vertex_colors = !mesh.colors.empty() && !uniform_colors(mesh);
  if (vertex_colors) {
    m->mColors[0] = new aiColor4D[n];
    for (unsigned i = 0; i < n; ++i) {
      const auto& c = mesh.colors[i];
      m->mColors[0][i] = aiColor4D(c.x(), c.y(), c.z(), 1.f);
    }
  }
  m->mNumFaces = static_cast<unsigned>(mesh.triangles.size());
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    m->mFaces[f].mNumIndices = 3;
    m->mFaces[f].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k)
      m->mFaces[f].mIndices[k] = static_cast<unsigned>(mesh.triangles[f][k]);
  }

  auto* material = new aiMaterial();
  const aiString material_name(mesh.name.empty() ? std::string("material") : mesh.name);
  material->AddProperty(&material_name, AI_MATKEY_NAME);
  const Eigen::Vector3f kd =
      (mesh.colors.empty() || vertex_colors) ? Eigen::Vector3f::Ones() : mesh.colors.front();
  const aiColor3D diffuse(kd.x(), kd.y(), kd.z());
  material->AddProperty(&diffuse, 1, AI_MATKEY_COLOR_DIFFUSE);
  if (!texture_file.empty()) {
    const aiString texture(texture_file);
    material->AddProperty(&texture, AI_MATKEY_TEXTURE_DIFFUSE(0));
  }

  scene.mNumMeshes = 1;
  scene.mMeshes = new aiMesh* [1] { m };
  scene.mNumMaterials = 1;
  scene.mMaterials = new aiMaterial* [1] { material };
  scene.mRootNode = new aiNode();
  scene.mRootNode->mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
}

void check_savable(const core::Mesh& mesh, const std::string& path) {
  const size_t n = mesh.positions.size();
  core::check(n > 0 && !mesh.triangles.empty(), "{}: cannot save an empty mesh", path);
  core::check(mesh.normals.empty() || mesh.normals.size() == n, "{}: {} normals for {} vertices",
              path, mesh.normals.size(), n);
  core::check(mesh.colors.empty() || mesh.colors.size() == n, "{}: {} colours for {} vertices",
              path, mesh.colors.size(), n);
  core::check(mesh.uvs.empty() || mesh.uvs.size() == n, "{}: {} uvs for {} vertices", path,
              mesh.uvs.size(), n);
  core::check(mesh.texture.empty() || (!mesh.uvs.empty() && mesh.texture.type() == CV_8UC3),
              "{}: a texture needs uvs and must be CV_8UC3", path);
  for (const auto& t : mesh.triangles) {
    core::check(t.minCoeff() >= 0 && t.maxCoeff() < static_cast<int>(n),
                "{}: triangle ({}, {}, {}) indexes past {} vertices", path, t[0], t[1], t[2], n);
  }
}

fs::path temp_folder(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  return target.parent_path() /
         fmt::format(".{}.tmp.{}.{}", target.filename().string(), ::getpid(), counter++);
}

}  // namespace

void save_mesh_obj(const core::Mesh& mesh, const std::string& path) {
  check_savable(mesh, path);
  const fs::path target = fs::absolute(path);
  fs::create_directories(target.parent_path());
  const std::string stem = target.stem().string();
  const std::string texture_file = mesh.texture.empty() ? "" : stem + ".png";
  const fs::path temp = temp_folder(target);
  fs::create_directories(temp);
  try {
    if (!texture_file.empty()) {
      cv::Mat bgr;
      cv::cvtColor(mesh.texture, bgr, cv::COLOR_RGB2BGR);
      core::check(cv::imwrite((temp / texture_file).string(), bgr), "{}: cannot write texture {}",
                  path, (temp / texture_file).string());
    }
    aiScene scene;
    fill_scene(mesh, texture_file, scene);
    Assimp::Exporter exporter;
    const fs::path temp_obj = temp / (stem + ".obj");
    core::check(exporter.Export(&scene, "obj", temp_obj.string()) == AI_SUCCESS,
                "{}: assimp cannot export it: {}", path, exporter.GetErrorString());
    // The OBJ goes last: once it is visible, its MTL and texture already are.
    const fs::path mtl = stem + ".mtl";
    if (!texture_file.empty()) fs::rename(temp / texture_file, target.parent_path() / texture_file);
    fs::rename(temp / mtl, target.parent_path() / mtl);
    fs::rename(temp_obj, target);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(temp, ignored);
    throw;
  }
  fs::remove_all(temp);
}

}  // namespace sixpack::data
