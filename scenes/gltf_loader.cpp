#include "scenes/gltf_loader.h"

#include <spdlog/spdlog.h>
// The Debian package ships tinygltf compiled as libtinygltf.so: include the declarations only,
// never TINYGLTF_IMPLEMENTATION (a second copy of the parser and of stb_image would clash).
#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "core/error.h"
#include "core/image_io.h"
#include "scenes/scene_limits.h"

namespace fxt {

namespace fs = std::filesystem;

// glTF buffers are little-endian; reading them with memcpy is only right on a host that is too.
static_assert(std::endian::native == std::endian::little);

namespace {

std::string lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// tinygltf reports several problems as newline-separated lines; one line reads better inside
// an fxt::Error or a log entry.
std::string oneLine(const std::string& text) {
  std::string out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    if (!line.empty()) out += (out.empty() ? "" : "; ") + line;
    start = end + 1;
  }
  return out;
}

bool isDataUri(const std::string& uri) { return uri.rfind("data:", 0) == 0; }

// glTF URIs are percent-encoded (RFC 3986); the file on disk has the decoded name.
std::string percentDecode(const std::string& uri) {
  std::string out;
  out.reserve(uri.size());
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
      out += static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

const char* typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
  }
  return "unknown type";
}

int componentsOf(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
  }
  return 0;
}

const char* componentTypeName(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_INT:
      return "INT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return "FLOAT";
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return "DOUBLE";
  }
  return "unknown component type";
}

std::size_t componentSize(int componentType) {
  switch (componentType) {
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
  }
  return 0;
}

const char* modeName(int mode) {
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
  }
  return "unknown mode";
}

template <typename T>
T readRaw(const unsigned char* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  return value;
}

// A bounds-checked window onto one accessor's elements inside its buffer.
struct AccessorView {
  const unsigned char* first = nullptr;  // element 0, component 0
  std::size_t stride = 0;
  std::size_t count = 0;
  int componentType = 0;
  int components = 0;
  bool normalized = false;

  [[nodiscard]] const unsigned char* at(std::size_t element, int component) const {
    return first + element * stride +
           static_cast<std::size_t>(component) * componentSize(componentType);
  }

  // The value as the glTF spec defines it: normalized integers map to [0, 1] or [-1, 1].
  [[nodiscard]] double value(std::size_t element, int component) const {
    const unsigned char* p = at(element, component);
    switch (componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return readRaw<float>(p);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
        const double v = readRaw<std::uint8_t>(p);
        return normalized ? v / 255.0 : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        const double v = readRaw<std::uint16_t>(p);
        return normalized ? v / 65535.0 : v;
      }
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const double v = readRaw<std::int8_t>(p);
        return normalized ? std::max(v / 127.0, -1.0) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        const double v = readRaw<std::int16_t>(p);
        return normalized ? std::max(v / 32767.0, -1.0) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        return readRaw<std::uint32_t>(p);
      case TINYGLTF_COMPONENT_TYPE_INT:
        return readRaw<std::int32_t>(p);
    }
    failInvariant(__FILE__, __LINE__,
                  fmt::format("component type {} passed the format check", componentType));
  }

  [[nodiscard]] std::uint32_t index(std::size_t element) const {
    const unsigned char* p = at(element, 0);
    switch (componentType) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return readRaw<std::uint8_t>(p);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return readRaw<std::uint16_t>(p);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        return readRaw<std::uint32_t>(p);
    }
    failInvariant(__FILE__, __LINE__,
                  fmt::format("index component type {} passed the format check", componentType));
  }
};

// tinygltf hands an embedded image's bufferView to the decoder as `&buffer.data[byteOffset]`
// and `byteLength` without checking either against the buffer (2.7.0), so a hostile view makes
// stb_image read past the buffer. This loader checks the view against the buffer first (the
// model being parsed is the user pointer: tinygltf fills it in place, buffers before images),
// then decodes with tinygltf's own stb_image loader. A file image's bytes are its own vector.
bool loadImageInBounds(tinygltf::Image* image, const int index, std::string* err, std::string* warn,
                       int width, int height, const unsigned char* bytes, int size, void* model) {
  if (image->bufferView >= 0) {
    const auto& m = *static_cast<const tinygltf::Model*>(model);
    const auto view = static_cast<std::size_t>(image->bufferView);
    const tinygltf::BufferView& bv = m.bufferViews.at(view);  // tinygltf checked both indices
    const tinygltf::Buffer& buffer = m.buffers.at(static_cast<std::size_t>(bv.buffer));
    const std::size_t have = buffer.data.size();
    if (bv.byteOffset > have || bv.byteLength > have - bv.byteOffset ||
        bv.byteLength > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      if (err) {
        *err += fmt::format("image {}: bufferView {} (bytes {} + {}) runs past the end of buffer {} "
                            "({} bytes)\n", index, image->bufferView, bv.byteOffset, bv.byteLength,
                            bv.buffer, have);
      }
      return false;
    }
    bytes = buffer.data.data() + bv.byteOffset;
  }
  return tinygltf::LoadImageData(image, index, err, warn, width, height, bytes, size, nullptr);
}

// Every file tinygltf opens (the glTF itself, external buffers and images) passes through here:
// the path must lie inside the scene's folder (symlinks resolved) unless allowed, and be a
// regular file. tinygltf joins a URI to the glTF's folder, then tries it relative to the working
// directory; that fallback is refused, so a URI always means one file. An absolute URI means
// that path (and so is outside unless allowed). A refusal is kept and reported after loading,
// because tinygltf treats an unreadable image as a mere warning.
class AssetGate {
 public:
  AssetGate(const fs::path& glTF, const fs::path& folder, bool allowOutside)
      : folder_(resolvedPath(folder)), gltfFolder_(glTF.parent_path()), allowOutside_(allowOutside) {
    // tinygltf's base folder is exactly this (GetBaseDir), joined with '/' (JoinPath).
    const std::string file = glTF.string();
    const std::size_t slash = file.find_last_of("/\\");
    base_ = slash == std::string::npos ? std::string() : file.substr(0, slash);
  }

  tinygltf::FsCallbacks callbacks() {
    return {&AssetGate::exists, &AssetGate::expand, &AssetGate::read, nullptr, this};
  }

  [[nodiscard]] const std::string& refusal() const { return refusal_; }

 private:
  // The file `path` (as tinygltf joined it) means, or nullopt when it must not be opened.
  std::optional<fs::path> admit(const std::string& path) {
    if (path.rfind("./", 0) == 0) return std::nullopt;  // the working-directory fallback
    const std::string prefix = base_.empty() ? std::string() : base_ + "/";
    const std::string uri = path.rfind(prefix, 0) == 0 ? path.substr(prefix.size()) : path;
    if (uri.find('\0') != std::string::npos) {
      refuse(fmt::format("the asset path '{}' contains a NUL character", uri.c_str()));
      return std::nullopt;
    }
    const fs::path resolved = resolvedPath(uri.rfind('/', 0) == 0 ? fs::path(uri) : gltfFolder_ / uri);
    if (!allowOutside_ && !isInsideFolder(resolved, folder_)) {
      refuse(outsideFolderMessage(uri, resolved, folder_));
      return std::nullopt;
    }
    std::error_code ec;
    if (fs::is_regular_file(resolved, ec)) return resolved;
    if (fs::exists(resolved, ec)) {
      refuse(fmt::format("the asset '{}' ({}) is {}, not a regular file", uri, resolved.string(),
                         fileKind(resolved)));
    }
    return std::nullopt;
  }

  void refuse(std::string why) {
    if (refusal_.empty()) refusal_ = std::move(why);
  }

  static bool exists(const std::string& path, void* self) {
    return static_cast<AssetGate*>(self)->admit(path).has_value();
  }

  // No expansion of '~' or '$VAR': a URI names a file relative to the glTF, nothing else.
  static std::string expand(const std::string& path, void*) { return path; }

  static bool read(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void* self) {
    const auto file = static_cast<AssetGate*>(self)->admit(path);
    if (!file) {
      if (err) *err += "refused: " + path + "\n";
      return false;
    }
    std::ifstream in(*file, std::ios::binary);
    if (!in) {
      if (err) *err += "cannot open " + file->string() + "\n";
      return false;
    }
    out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) {
      if (err) *err += "cannot read " + file->string() + "\n";
      return false;
    }
    // tinygltf reads byte 0 of what it gets without looking (as its own reader refuses this).
    if (out->empty()) {
      if (err) *err += "the file is empty: " + file->string() + "\n";
      return false;
    }
    return true;
  }

  fs::path folder_;      // the scene's folder, resolved
  fs::path gltfFolder_;  // relative URIs resolve here
  bool allowOutside_;
  std::string base_;
  std::string refusal_;
};

// A node's `matrix` as TRS. glTF only allows matrices that are TRS products; anything else
// (shear, projection, a zero scale) cannot be animated or interpolated as a TransformTrack.
std::optional<Trs> decomposeMatrix(const dmat4& m, std::string* why) {
  const double projective = std::abs(m[0][3]) + std::abs(m[1][3]) + std::abs(m[2][3]) +
                            std::abs(m[3][3] - 1.0);
  if (projective > 1e-9) {
    *why = "its last row is not (0, 0, 0, 1)";
    return std::nullopt;
  }
  std::array<dvec3, 3> axes{dvec3(m[0]), dvec3(m[1]), dvec3(m[2])};
  Trs trs;
  trs.translation = dvec3(m[3]);
  double largest = 0.0;
  for (const auto& a : axes) largest = std::max(largest, glm::length(a));
  for (int i = 0; i < 3; ++i) {
    const double s = glm::length(axes[static_cast<std::size_t>(i)]);
    // Zero relative to the other axes (a flattened node has no rotation to recover).
    if (!(largest > 0.0) || !(s > 1e-12 * largest)) {
      *why = "it has a zero scale";
      return std::nullopt;
    }
    trs.scale[i] = s;
    axes[static_cast<std::size_t>(i)] /= s;
  }
  // Tolerance for matrices written in float precision by exporters; real shear is far larger.
  constexpr double kShearTolerance = 1e-5;
  if (std::abs(glm::dot(axes[0], axes[1])) > kShearTolerance ||
      std::abs(glm::dot(axes[0], axes[2])) > kShearTolerance ||
      std::abs(glm::dot(axes[1], axes[2])) > kShearTolerance) {
    *why = "it has shear (its axes are not orthogonal)";
    return std::nullopt;
  }
  // A mirror: one negative scale and a proper rotation.
  if (glm::dot(glm::cross(axes[0], axes[1]), axes[2]) < 0.0) {
    trs.scale.x = -trs.scale.x;
    axes[0] = -axes[0];
  }
  trs.rotation = glm::normalize(glm::quat_cast(glm::dmat3(axes[0], axes[1], axes[2])));
  return trs;
}

// One import: the parsed model, and where its pieces went in the Scene.
class Importer {
 public:
  Importer(Scene& scene, const fs::path& file, const GltfImportOptions& options)
      : scene_(scene), file_(file), fileName_(file.string()), options_(options) {}

  GltfImport run(int parentNode) {
    FXT_CHECK(parentNode >= -1 && parentNode < static_cast<int>(scene_.nodes.size()));
    if (!(scene_.framesPerSecond > 0.0) || !std::isfinite(scene_.framesPerSecond)) {
      throw makeError("{}: framesPerSecond must be positive and finite, got {}", fileName_,
                      scene_.framesPerSecond);
    }
    if (!(std::abs(options_.animationStartSeconds) <= limits::kMaxSeconds)) {
      throw makeError("{}: animation start time must be finite and at most {} s, got {}",
                      fileName_, limits::kMaxSeconds, options_.animationStartSeconds);
    }
    load();
    nodeMap_.assign(model_.nodes.size(), -1);
    materialMap_.assign(model_.materials.size(), -1);
    imageMap_.assign(model_.images.size(), kNotDecoded);
    for (const auto& ext : model_.extensionsRequired) {
      spdlog::warn("{}: required extension {} is not supported; the result may be wrong",
                   fileName_, ext);
    }
    for (int root : rootNodes()) {
      result_.rootNodes.push_back(addHierarchy(root, parentNode));
    }
    applyAnimation();
    return std::move(result_);
  }

 private:
  static constexpr int kNotDecoded = -2;

  void load() {
    const std::string ext = lowercase(file_.extension().string());
    if (ext != ".gltf" && ext != ".glb") {
      throw makeError("{}: not a glTF file (expected the extension .gltf or .glb)", fileName_);
    }
    requireRegularFile(file_, fmt::format("{}: cannot open glTF", fileName_));
    std::error_code ec;
    // An absolute path, so that the gate can tell tinygltf's working-directory fallback apart.
    const fs::path absolute = fs::absolute(file_);
    AssetGate gate(absolute,
                   options_.assetFolder.empty() ? absolute.parent_path() : options_.assetFolder,
                   options_.allowOutsideAssets);
    tinygltf::TinyGLTF loader;
    loader.SetFsCallbacks(gate.callbacks());
    loader.SetImageLoader(&loadImageInBounds, &model_);
    std::string err;
    std::string warn;
    bool ok = false;
    try {
      ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model_, &err, &warn, absolute.string())
                         : loader.LoadASCIIFromFile(&model_, &err, &warn, absolute.string());
    } catch (const std::exception& e) {
      // tinygltf parses untrusted bytes; whatever it throws on them is bad input, not a bug here.
      throw makeError("{}: cannot load glTF: {}", fileName_, e.what());
    }
    if (!gate.refusal().empty()) throw makeError("{}: {}", fileName_, gate.refusal());
    if (!ok) {
      std::string why = oneLine(err);
      const std::string warnings = oneLine(warn);
      if (!warnings.empty()) why += (why.empty() ? "" : "; ") + warnings;
      throw makeError("{}: cannot load glTF: {}", fileName_, why.empty() ? "unknown error" : why);
    }
    if (const std::string warnings = oneLine(warn); !warnings.empty()) {
      spdlog::warn("{}: {}", fileName_, warnings);
    }
    addAssetFile(file_);
    // tinygltf has read every external buffer (or failed above) and tried every image.
    for (const auto& buffer : model_.buffers) {
      if (!buffer.uri.empty() && !isDataUri(buffer.uri)) addAssetFile(externalPath(buffer.uri));
    }
    for (const auto& image : model_.images) {
      if (image.uri.empty() || isDataUri(image.uri)) continue;
      const fs::path path = externalPath(image.uri);
      if (fs::is_regular_file(path, ec)) addAssetFile(path);
    }
  }

  [[nodiscard]] fs::path externalPath(const std::string& uri) const {
    return file_.parent_path() / percentDecode(uri);
  }

  void addAssetFile(const fs::path& path) {
    auto& files = scene_.assetFiles;
    if (std::find(files.begin(), files.end(), path) == files.end()) files.push_back(path);
  }

  std::vector<int> rootNodes() const {
    const int sceneCount = static_cast<int>(model_.scenes.size());
    if (model_.defaultScene >= sceneCount) {
      throw makeError("{}: default scene {} does not exist ({} scenes)", fileName_,
                      model_.defaultScene, sceneCount);
    }
    if (sceneCount > 0) {
      return model_.scenes[static_cast<std::size_t>(std::max(model_.defaultScene, 0))].nodes;
    }
    // No scenes: every node that is nobody's child is a root.
    std::vector<bool> isChild(model_.nodes.size(), false);
    for (const auto& node : model_.nodes) {
      for (int child : node.children) {
        if (child >= 0 && child < static_cast<int>(isChild.size())) {
          isChild[static_cast<std::size_t>(child)] = true;
        }
      }
    }
    std::vector<int> roots;
    for (std::size_t i = 0; i < isChild.size(); ++i) {
      if (!isChild[i]) roots.push_back(static_cast<int>(i));
    }
    return roots;
  }

  std::string nodeName(int index) const {
    const auto& name = model_.nodes[static_cast<std::size_t>(index)].name;
    return name.empty() ? fmt::format("node{}", index) : name;
  }

  // Depth first with an explicit stack (a deep file cannot overflow the call stack), parents
  // before children, as Scene::addNode requires.
  int addHierarchy(int root, int parentNode) {
    struct Pending {
      int gltfNode;
      int parent;
    };
    std::vector<Pending> stack{{root, parentNode}};
    int rootIndex = -1;
    while (!stack.empty()) {
      const Pending p = stack.back();
      stack.pop_back();
      if (p.gltfNode < 0 || p.gltfNode >= static_cast<int>(model_.nodes.size())) {
        throw makeError("{}: node {} does not exist ({} nodes)", fileName_, p.gltfNode,
                        model_.nodes.size());
      }
      if (nodeMap_[static_cast<std::size_t>(p.gltfNode)] >= 0) {
        throw makeError("{}: node {} is reached twice; the node hierarchy must be a tree",
                        fileName_, p.gltfNode);
      }
      const int index = addNode(p.gltfNode, p.parent);
      if (rootIndex < 0) rootIndex = index;
      const auto& children = model_.nodes[static_cast<std::size_t>(p.gltfNode)].children;
      for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back({*it, index});
    }
    return rootIndex;
  }

  int addNode(int gltfIndex, int parent) {
    const tinygltf::Node& gn = model_.nodes[static_cast<std::size_t>(gltfIndex)];
    Node node;
    node.name = nodeName(gltfIndex);
    node.parent = parent;
    node.track.rest = restPose(gn, gltfIndex);
    const int index = scene_.addNode(std::move(node));
    nodeMap_[static_cast<std::size_t>(gltfIndex)] = index;

    if (gn.mesh >= 0) {
      if (gn.mesh >= static_cast<int>(model_.meshes.size())) {
        throw makeError("{}: node {} refers to mesh {}, but the file has {}", fileName_,
                        gltfIndex, gn.mesh, model_.meshes.size());
      }
      if (gn.skin >= 0) {
        spdlog::warn("{}: node '{}' is skinned; skinning is ignored (the mesh stays in its bind "
                     "pose)", fileName_, nodeName(gltfIndex));
      }
      const auto& primitives = model_.meshes[static_cast<std::size_t>(gn.mesh)].primitives;
      for (std::size_t k = 0; k < primitives.size(); ++k) {
        const int mesh = meshFor(gn.mesh, static_cast<int>(k));
        if (mesh < 0) continue;
        scene_.instances.push_back(Instance{nodeName(gltfIndex), mesh, index});
        ++result_.instances;
      }
    }
    if (gn.camera >= 0) addCamera(gn.camera, gltfIndex, index);
    return index;
  }

  Trs restPose(const tinygltf::Node& gn, int gltfIndex) const {
    auto finite = [](const std::vector<double>& v) {
      return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    };
    const std::string where = fmt::format("{}: node {} ('{}')", fileName_, gltfIndex,
                                          nodeName(gltfIndex));
    if (!gn.matrix.empty()) {
      if (gn.matrix.size() != 16 || !finite(gn.matrix)) {
        throw makeError("{}: matrix must be 16 finite numbers", where);
      }
      dmat4 m;
      for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) m[c][r] = gn.matrix[static_cast<std::size_t>(c * 4 + r)];
      }
      std::string why;
      const auto trs = decomposeMatrix(m, &why);
      if (!trs) throw makeError("{}: matrix is not a translation-rotation-scale: {}", where, why);
      limits::checkTranslation(trs->translation, limits::kMaxObjectCoordinate,
                               where + ": matrix translation");
      limits::checkScale(trs->scale, where + ": matrix scale");
      return *trs;
    }
    Trs trs;
    if (!gn.translation.empty()) {
      if (gn.translation.size() != 3 || !finite(gn.translation)) {
        throw makeError("{}: translation must be 3 finite numbers", where);
      }
      trs.translation = dvec3(gn.translation[0], gn.translation[1], gn.translation[2]);
      limits::checkTranslation(trs.translation, limits::kMaxObjectCoordinate, where + ": translation");
    }
    if (!gn.rotation.empty()) {
      if (gn.rotation.size() != 4 || !finite(gn.rotation)) {
        throw makeError("{}: rotation must be 4 finite numbers", where);
      }
      // glTF stores x, y, z, w; glm's constructor takes w first.
      const dquat q(gn.rotation[3], gn.rotation[0], gn.rotation[1], gn.rotation[2]);
      limits::checkQuaternion(q, where + ": rotation");
      trs.rotation = glm::normalize(q);
    }
    if (!gn.scale.empty()) {
      if (gn.scale.size() != 3 || !finite(gn.scale)) {
        throw makeError("{}: scale must be 3 finite numbers", where);
      }
      trs.scale = dvec3(gn.scale[0], gn.scale[1], gn.scale[2]);
      limits::checkScale(trs.scale, where + ": scale");
    }
    return trs;
  }

  void addCamera(int cameraIndex, int gltfNode, int sceneNode) {
    if (cameraIndex >= static_cast<int>(model_.cameras.size())) {
      throw makeError("{}: node {} refers to camera {}, but the file has {}", fileName_, gltfNode,
                      cameraIndex, model_.cameras.size());
    }
    const tinygltf::Camera& gc = model_.cameras[static_cast<std::size_t>(cameraIndex)];
    if (gc.type != "perspective") {
      spdlog::warn("{}: camera {} on node '{}' is {}; only perspective cameras are used, it is "
                   "ignored", fileName_, cameraIndex, nodeName(gltfNode), gc.type);
      return;
    }
    const auto& p = gc.perspective;
    const std::string where = fmt::format("{}: camera {}", fileName_, cameraIndex);
    if (!(p.yfov > 0.0 && p.yfov < kPi)) {
      throw makeError("{}: yfov must be in (0, pi) radians, got {}", where, p.yfov);
    }
    if (!(p.znear >= limits::kMinNear && p.znear <= limits::kMaxWorldCoordinate)) {
      throw makeError("{}: znear must lie in [{}, {}], got {}", where, limits::kMinNear,
                      limits::kMaxWorldCoordinate, p.znear);
    }
    GltfCamera camera;
    camera.node = sceneNode;
    camera.fovYDegrees = p.yfov * 180.0 / kPi;
    camera.nearPlane = p.znear;
    if (p.zfar != 0.0) {  // tinygltf's 0 is glTF's absent zfar: an infinite projection
      if (!(p.zfar > p.znear) || !(p.zfar <= limits::kMaxFar)) {
        throw makeError("{}: zfar must be greater than znear ({}) and at most {}, got {}", where,
                        p.znear, limits::kMaxFar, p.zfar);
      }
      camera.farPlane = p.zfar;
    } else if (!(camera.farPlane > camera.nearPlane)) {
      throw makeError("{}: znear {} is beyond the default far plane {} used for an infinite "
                      "projection", where, p.znear, camera.farPlane);
    }
    result_.cameras.push_back(camera);
  }

  // ---- accessors ----

  AccessorView view(int index, const std::string& role, int type,
                    std::initializer_list<int> componentTypes, bool intsNormalized) const {
    if (index < 0 || index >= static_cast<int>(model_.accessors.size())) {
      throw makeError("{}: {} refers to accessor {}, but the file has {}", fileName_, role, index,
                      model_.accessors.size());
    }
    const tinygltf::Accessor& a = model_.accessors[static_cast<std::size_t>(index)];
    const std::string where =
        a.name.empty() ? fmt::format("{}: accessor {} ({})", fileName_, index, role)
                       : fmt::format("{}: accessor {} '{}' ({})", fileName_, index, a.name, role);
    if (a.type != type || std::find(componentTypes.begin(), componentTypes.end(),
                                    a.componentType) == componentTypes.end()) {
      std::string allowed;
      for (int ct : componentTypes) allowed += (allowed.empty() ? "" : " or ") +
                                                std::string(componentTypeName(ct));
      throw makeError("{}: expected {} of {}, got {} of {}", where, typeName(type), allowed,
                      typeName(a.type), componentTypeName(a.componentType));
    }
    const bool isInt = a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT;
    if (isInt && intsNormalized && !a.normalized) {
      throw makeError("{}: integer {} must be normalized", where,
                      componentTypeName(a.componentType));
    }
    if (a.sparse.isSparse) throw makeError("{}: sparse accessors are not supported", where);
    if (a.bufferView < 0) {
      throw makeError("{}: has no bufferView (zero-filled accessors are not supported)", where);
    }
    if (a.bufferView >= static_cast<int>(model_.bufferViews.size())) {
      throw makeError("{}: refers to bufferView {}, but the file has {}", where, a.bufferView,
                      model_.bufferViews.size());
    }
    const tinygltf::BufferView& bv = model_.bufferViews[static_cast<std::size_t>(a.bufferView)];
    if (bv.buffer < 0 || bv.buffer >= static_cast<int>(model_.buffers.size())) {
      throw makeError("{}: bufferView {} refers to buffer {}, but the file has {}", where,
                      a.bufferView, bv.buffer, model_.buffers.size());
    }
    const std::size_t bufferSize = model_.buffers[static_cast<std::size_t>(bv.buffer)].data.size();
    if (bv.byteLength > bufferSize || bv.byteOffset > bufferSize - bv.byteLength) {
      throw makeError("{}: bufferView {} (bytes {} + {}) runs past the end of buffer {} ({} "
                      "bytes)", where, a.bufferView, bv.byteOffset, bv.byteLength, bv.buffer,
                      bufferSize);
    }
    AccessorView v;
    v.componentType = a.componentType;
    v.components = componentsOf(a.type);
    v.normalized = a.normalized;
    v.count = a.count;
    const std::size_t elementSize = static_cast<std::size_t>(v.components) *
                                    componentSize(a.componentType);
    v.stride = bv.byteStride != 0 ? bv.byteStride : elementSize;
    if (v.stride < elementSize) {
      throw makeError("{}: bufferView {} byteStride {} is smaller than one element ({} bytes)",
                      where, a.bufferView, bv.byteStride, elementSize);
    }
    // Every byte of every element must lie inside the view; written so nothing overflows.
    if (v.count > 0) {
      const bool fits = a.byteOffset <= bv.byteLength &&
                        elementSize <= bv.byteLength - a.byteOffset &&
                        v.count - 1 <= (bv.byteLength - a.byteOffset - elementSize) / v.stride;
      if (!fits) {
        throw makeError("{}: runs past the end of bufferView {} ({} bytes): {} elements of {} "
                        "bytes, stride {}, from byte {}", where, a.bufferView, bv.byteLength,
                        v.count, elementSize, v.stride, a.byteOffset);
      }
      v.first = model_.buffers[static_cast<std::size_t>(bv.buffer)].data.data() + bv.byteOffset +
                a.byteOffset;
    }
    return v;
  }

  // ---- meshes ----

  int meshFor(int gltfMesh, int primitive) {
    const auto key = std::make_pair(gltfMesh, primitive);
    if (auto it = meshMap_.find(key); it != meshMap_.end()) return it->second;
    const int mesh = convertPrimitive(gltfMesh, primitive);
    meshMap_[key] = mesh;
    return mesh;
  }

  int convertPrimitive(int gltfMesh, int k) {
    const tinygltf::Mesh& gm = model_.meshes[static_cast<std::size_t>(gltfMesh)];
    const tinygltf::Primitive& prim = gm.primitives[static_cast<std::size_t>(k)];
    const std::string label = gm.name.empty() ? fmt::format("{}", gltfMesh)
                                              : fmt::format("'{}'", gm.name);
    const std::string element = fmt::format("mesh {} primitive {}", label, k);
    const std::string where = fmt::format("{}: {}", fileName_, element);
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      spdlog::warn("{}: mode {} is not triangles; skipped", where, modeName(mode));
      return -1;
    }
    if (!prim.targets.empty()) {
      spdlog::warn("{}: morph targets are ignored (the mesh keeps its base shape)", where);
    }
    const auto position = prim.attributes.find("POSITION");
    if (position == prim.attributes.end()) throw makeError("{}: has no POSITION attribute", where);

    Mesh mesh;
    mesh.name = gm.name.empty() ? fmt::format("mesh{}", gltfMesh) : gm.name;
    if (gm.primitives.size() > 1) mesh.name += fmt::format("[{}]", k);

    const AccessorView pos = view(position->second, element + " POSITION", TINYGLTF_TYPE_VEC3,
                                  {TINYGLTF_COMPONENT_TYPE_FLOAT}, false);
    mesh.positions.resize(pos.count);
    for (std::size_t i = 0; i < pos.count; ++i) {
      mesh.positions[i] = vec3(readRaw<float>(pos.at(i, 0)), readRaw<float>(pos.at(i, 1)),
                               readRaw<float>(pos.at(i, 2)));
    }

    if (const auto uv = prim.attributes.find("TEXCOORD_0"); uv != prim.attributes.end()) {
      const AccessorView tex =
          view(uv->second, element + " TEXCOORD_0",
               TINYGLTF_TYPE_VEC2,
               {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
               true);
      mesh.uvs.resize(tex.count);
      for (std::size_t i = 0; i < tex.count; ++i) {
        mesh.uvs[i] =
            vec2(static_cast<float>(tex.value(i, 0)), static_cast<float>(tex.value(i, 1)));
      }
    }

    std::vector<std::uint32_t> indices;
    if (prim.indices >= 0) {
      const AccessorView idx =
          view(prim.indices, element + " indices",
               TINYGLTF_TYPE_SCALAR,
               {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
               false);
      indices.resize(idx.count);
      for (std::size_t i = 0; i < idx.count; ++i) indices[i] = idx.index(i);
    } else {
      if (pos.count > std::numeric_limits<std::uint32_t>::max()) {
        throw makeError("{}: {} vertices are too many for 32-bit indices", where, pos.count);
      }
      indices.resize(pos.count);
      for (std::size_t i = 0; i < pos.count; ++i) indices[i] = static_cast<std::uint32_t>(i);
    }
    mesh.triangles = assembleTriangles(indices, mode, where);
    mesh.material = prim.material >= 0 ? materialFor(prim.material, where) : defaultMaterial();
    validateMesh(mesh, where, options_.degenerateTriangles);
    scene_.meshes.push_back(std::move(mesh));
    return static_cast<int>(scene_.meshes.size()) - 1;
  }

  static std::vector<uvec3> assembleTriangles(const std::vector<std::uint32_t>& indices, int mode,
                                              const std::string& where) {
    std::vector<uvec3> triangles;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (indices.size() % 3 != 0) {
        throw makeError("{}: {} indices (or vertices) are not a whole number of triangles", where,
                        indices.size());
      }
      triangles.reserve(indices.size() / 3);
      for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
        triangles.emplace_back(indices[i], indices[i + 1], indices[i + 2]);
      }
      return triangles;
    }
    // Strips and fans, with the windings of the glTF spec (section 3.7.2.1). A triangle that
    // repeats an index is how strips are stitched together, not bad geometry: leave it out
    // here rather than let validateMesh call it degenerate.
    for (std::size_t i = 0; i + 2 < indices.size(); ++i) {
      uvec3 t;
      if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        t = i % 2 == 0 ? uvec3(indices[i], indices[i + 1], indices[i + 2])
                       : uvec3(indices[i + 1], indices[i], indices[i + 2]);
      } else {
        t = uvec3(indices[i + 1], indices[i + 2], indices[0]);
      }
      if (t.x == t.y || t.y == t.z || t.x == t.z) continue;
      triangles.push_back(t);
    }
    return triangles;
  }

  // ---- materials and textures ----

  int defaultMaterial() {
    if (defaultMaterial_ < 0) {
      Material m;
      m.name = "default";
      scene_.materials.push_back(m);
      defaultMaterial_ = static_cast<int>(scene_.materials.size()) - 1;
    }
    return defaultMaterial_;
  }

  int materialFor(int index, const std::string& user) {
    if (index >= static_cast<int>(model_.materials.size())) {
      throw makeError("{}: refers to material {}, but the file has {}", user, index,
                      model_.materials.size());
    }
    int& mapped = materialMap_[static_cast<std::size_t>(index)];
    if (mapped >= 0) return mapped;

    const tinygltf::Material& gm = model_.materials[static_cast<std::size_t>(index)];
    Material m;
    m.name = gm.name.empty() ? fmt::format("material{}", index) : gm.name;
    const std::string where = fmt::format("{}: material {} ('{}')", fileName_, index, m.name);
    const auto& factor = gm.pbrMetallicRoughness.baseColorFactor;
    if (factor.size() != 4 ||
        !std::all_of(factor.begin(), factor.end(), [](double x) { return std::isfinite(x); })) {
      throw makeError("{}: baseColorFactor must be 4 finite numbers", where);
    }
    for (int c = 0; c < 3; ++c) {
      const double f = factor[static_cast<std::size_t>(c)];
      if (f < 0.0 || f > 1.0) {
        spdlog::warn("{}: baseColorFactor component {} = {} is outside [0, 1]; clamped", where, c,
                     f);
      }
      m.baseColorFactor[c] = static_cast<float>(std::clamp(f, 0.0, 1.0));
    }
    const auto& info = gm.pbrMetallicRoughness.baseColorTexture;
    if (info.index >= 0) m.baseColorTexture = baseColorTexture(info, where);
    scene_.materials.push_back(std::move(m));
    mapped = static_cast<int>(scene_.materials.size()) - 1;
    return mapped;
  }

  int baseColorTexture(const tinygltf::TextureInfo& info, const std::string& where) {
    if (info.index >= static_cast<int>(model_.textures.size())) {
      throw makeError("{}: baseColorTexture refers to texture {}, but the file has {}", where,
                      info.index, model_.textures.size());
    }
    if (info.texCoord != 0) {
      spdlog::warn("{}: baseColorTexture uses TEXCOORD_{}, only TEXCOORD_0 is read; using the "
                   "base color factor only", where, info.texCoord);
      return -1;
    }
    const int source = model_.textures[static_cast<std::size_t>(info.index)].source;
    if (source < 0) {
      spdlog::warn("{}: texture {} has no image this loader can read; using the base color "
                   "factor only", where, info.index);
      return -1;
    }
    if (source >= static_cast<int>(model_.images.size())) {
      throw makeError("{}: texture {} refers to image {}, but the file has {}", where, info.index,
                      source, model_.images.size());
    }
    const int texture = textureForImage(source);
    if (texture < 0) {
      const auto& image = model_.images[static_cast<std::size_t>(source)];
      const bool embedded = image.uri.empty() || isDataUri(image.uri);
      spdlog::warn("{}: image {} ({}) could not be loaded; using the base color factor only",
                   where, source, embedded ? "embedded" : "'" + image.uri + "'");
    }
    return texture;
  }

  // Decoded once per glTF image, however many materials share it.
  int textureForImage(int index) {
    int& mapped = imageMap_[static_cast<std::size_t>(index)];
    if (mapped != kNotDecoded) return mapped;
    const tinygltf::Image& image = model_.images[static_cast<std::size_t>(index)];
    if (image.image.empty()) {  // tinygltf keeps going, with a warning, when a file is missing
      mapped = -1;
      return mapped;
    }
    const std::string where = fmt::format("{}: image {}", fileName_, index);
    const int bytes = image.bits == 8 ? 1 : image.bits == 16 ? 2 : 0;
    if (bytes == 0 || image.component < 1 || image.component > 4 || image.width < 1 ||
        image.height < 1) {
      throw makeError("{}: unsupported decoded layout ({}x{}, {} channels of {} bits)", where,
                      image.width, image.height, image.component, image.bits);
    }
    const auto w = static_cast<std::size_t>(image.width);
    const auto h = static_cast<std::size_t>(image.height);
    const auto channels = static_cast<std::size_t>(image.component);
    if (image.image.size() != w * h * channels * static_cast<std::size_t>(bytes)) {
      throw makeError("{}: decoded size {} does not match {}x{}x{}x{} bytes", where,
                      image.image.size(), w, h, channels, bytes);
    }
    // sRGB decoding through a table for 8 bits: a 2k texture is millions of pow() calls.
    std::array<float, 256> table{};
    for (std::size_t i = 0; i < table.size(); ++i) {
      table[i] = srgbToLinear(static_cast<float>(i) / 255.0f);
    }
    auto encoded = [&](std::size_t texel, std::size_t c) -> float {
      const unsigned char* p = image.image.data() + (texel * channels + c) * bytes;
      if (bytes == 1) return static_cast<float>(*p) / 255.0f;
      return static_cast<float>(readRaw<std::uint16_t>(p)) / 65535.0f;
    };
    auto color = [&](std::size_t texel, std::size_t c) -> float {
      if (bytes == 1) return table[image.image[texel * channels + c]];
      return srgbToLinear(encoded(texel, c));
    };
    Texture texture;
    texture.name = !image.name.empty() ? image.name
                   : !image.uri.empty() && !isDataUri(image.uri) ? image.uri
                                                                 : fmt::format("image{}", index);
    texture.width = image.width;
    texture.height = image.height;
    texture.texels.resize(w * h);
    // Row 0 of the decoded image is its top row, as in fxt::Texture: no flip.
    for (std::size_t t = 0; t < w * h; ++t) {
      vec4& out = texture.texels[t];
      if (channels <= 2) {  // grey, grey + alpha
        const float g = color(t, 0);
        out = vec4(g, g, g, channels == 2 ? encoded(t, 1) : 1.0f);
      } else {
        out = vec4(color(t, 0), color(t, 1), color(t, 2), channels == 4 ? encoded(t, 3) : 1.0f);
      }
    }
    scene_.textures.push_back(std::move(texture));
    mapped = static_cast<int>(scene_.textures.size()) - 1;
    return mapped;
  }

  // ---- animation ----

  void applyAnimation() {
    const int chosen = options_.animation;
    const int count = static_cast<int>(model_.animations.size());
    if (chosen < -1) {
      throw makeError("{}: animation index must be -1 (none) or at least 0, got {}", fileName_,
                      chosen);
    }
    if (chosen == -1 || (chosen == 0 && count == 0)) return;
    if (chosen >= count) {
      throw makeError("{}: animation {} requested, but the file has {}", fileName_, chosen, count);
    }
    const tinygltf::Animation& anim = model_.animations[static_cast<std::size_t>(chosen)];
    const std::string animLabel = anim.name.empty()
                                      ? fmt::format("animation {}", chosen)
                                      : fmt::format("animation {} ('{}')", chosen, anim.name);
    std::map<std::pair<int, std::string>, std::size_t> seen;
    for (std::size_t c = 0; c < anim.channels.size(); ++c) {
      const tinygltf::AnimationChannel& channel = anim.channels[c];
      const std::string element = fmt::format("{} channel {}", animLabel, c);
      const std::string where = fmt::format("{}: {}", fileName_, element);
      const std::string& path = channel.target_path;
      if (path == "weights") {
        spdlog::warn("{}: morph target weights are not animated; ignored", where);
        continue;
      }
      if (path != "translation" && path != "rotation" && path != "scale") {
        spdlog::warn("{}: target path '{}' is not supported; ignored", where, path);
        continue;
      }
      if (channel.target_node < 0) {
        spdlog::warn("{}: has no target node; ignored", where);
        continue;
      }
      if (channel.target_node >= static_cast<int>(model_.nodes.size())) {
        throw makeError("{}: targets node {}, but the file has {}", where, channel.target_node,
                        model_.nodes.size());
      }
      const int node = nodeMap_[static_cast<std::size_t>(channel.target_node)];
      if (node < 0) continue;  // a node outside the imported scene: nothing to move
      if (auto [it, fresh] = seen.emplace(std::make_pair(channel.target_node, path), c); !fresh) {
        throw makeError("{}: targets the {} of node {} again (channel {} did already)", where,
                        path, channel.target_node, it->second);
      }
      if (channel.sampler < 0 || channel.sampler >= static_cast<int>(anim.samplers.size())) {
        throw makeError("{}: refers to sampler {}, but the animation has {}", where,
                        channel.sampler, anim.samplers.size());
      }
      const tinygltf::AnimationSampler& sampler =
          anim.samplers[static_cast<std::size_t>(channel.sampler)];
      Interpolation interpolation = Interpolation::Linear;
      if (sampler.interpolation == "STEP") {
        interpolation = Interpolation::Step;
      } else if (sampler.interpolation == "CUBICSPLINE") {
        throw makeError("{}: CUBICSPLINE interpolation is not supported; re-export the animation "
                        "with LINEAR or STEP keys", where);
      } else if (sampler.interpolation != "LINEAR") {
        throw makeError("{}: unknown interpolation '{}'", where, sampler.interpolation);
      }
      const std::string& role = element;
      const std::vector<double> times = keyTimes(sampler.input, role + " input", where);
      TransformTrack& track = scene_.nodes[static_cast<std::size_t>(node)].track;
      if (path == "rotation") {
        const AccessorView out = outputView(sampler.output, role + " output", TINYGLTF_TYPE_VEC4,
                                            times.size(), where, true);
        Keyframes<dquat> keys;
        keys.times = times;
        keys.interpolation = interpolation;
        for (std::size_t i = 0; i < out.count; ++i) {
          const dquat q(out.value(i, 3), out.value(i, 0), out.value(i, 1), out.value(i, 2));
          if (!std::isfinite(q.w) || !std::isfinite(q.x) || !std::isfinite(q.y) ||
              !std::isfinite(q.z) || !(glm::length(q) > 1e-6)) {
            throw makeError("{}: key {} is not a finite non-zero quaternion", where, i);
          }
          keys.values.push_back(glm::normalize(q));
        }
        track.rotationKeys = std::move(keys);
      } else {
        const AccessorView out = outputView(sampler.output, role + " output", TINYGLTF_TYPE_VEC3,
                                            times.size(), where, false);
        Keyframes<dvec3> keys;
        keys.times = times;
        keys.interpolation = interpolation;
        for (std::size_t i = 0; i < out.count; ++i) {
          const dvec3 v(out.value(i, 0), out.value(i, 1), out.value(i, 2));
          if (!isFinite(v)) throw makeError("{}: key {} is not finite", where, i);
          const std::string key = fmt::format("{}: key {}", where, i);
          if (path == "scale") {
            limits::checkScale(v, key);
          } else {
            limits::checkTranslation(v, limits::kMaxObjectCoordinate, key);
          }
          keys.values.push_back(v);
        }
        (path == "translation" ? track.translationKeys : track.scaleKeys) = std::move(keys);
      }
    }
  }

  // Key times in frames: frames = (seconds - start) * framesPerSecond.
  std::vector<double> keyTimes(int accessor, const std::string& role,
                               const std::string& where) const {
    const AccessorView in =
        view(accessor, role, TINYGLTF_TYPE_SCALAR, {TINYGLTF_COMPONENT_TYPE_FLOAT}, false);
    if (in.count == 0) throw makeError("{}: has no keys", where);
    std::vector<double> times(in.count);
    for (std::size_t i = 0; i < in.count; ++i) {
      const double seconds = in.value(i, 0);
      if (!(std::abs(seconds) <= limits::kMaxSeconds)) {
        throw makeError("{}: key time {} = {} s is beyond |t| <= {} s", where, i, seconds,
                        limits::kMaxSeconds);
      }
      times[i] = (seconds - options_.animationStartSeconds) * scene_.framesPerSecond;
      // Checked after the conversion, since that is what the track needs.
      if (i > 0 && !(times[i] > times[i - 1])) {
        throw makeError("{}: key times must be strictly increasing, but key {} ({} s) follows {} "
                        "s", where, i, seconds, in.value(i - 1, 0));
      }
    }
    return times;
  }

  AccessorView outputView(int accessor, const std::string& role, int type, std::size_t keys,
                          const std::string& where, bool rotation) const {
    // Rotations may also be normalized integers (glTF 2.0, section 3.11); the others are floats.
    const AccessorView out =
        rotation ? view(accessor, role, type,
                        {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                        true)
                 : view(accessor, role, type, {TINYGLTF_COMPONENT_TYPE_FLOAT}, true);
    if (out.count != keys) {
      throw makeError("{}: {} key times but {} values", where, keys, out.count);
    }
    return out;
  }

  Scene& scene_;
  fs::path file_;
  std::string fileName_;
  GltfImportOptions options_;
  tinygltf::Model model_;
  GltfImport result_;
  std::vector<int> nodeMap_;      // glTF node -> Scene node, -1 if not imported
  std::vector<int> materialMap_;  // glTF material -> Scene material, -1 until used
  std::vector<int> imageMap_;     // glTF image -> Scene texture, -1 unusable, kNotDecoded
  std::map<std::pair<int, int>, int> meshMap_;  // (glTF mesh, primitive) -> Scene mesh or -1
  int defaultMaterial_ = -1;
};

struct Bounds {
  dvec3 lo{std::numeric_limits<double>::infinity()};
  dvec3 hi{-std::numeric_limits<double>::infinity()};
};

Bounds worldBounds(const Scene& scene, double t) {
  Bounds b;
  for (const Instance& instance : scene.instances) {
    const dmat4 m = scene.worldTransform(instance.node, t);
    for (const vec3& p : scene.meshes[static_cast<std::size_t>(instance.mesh)].positions) {
      const dvec3 w = dvec3(m * dvec4(dvec3(p), 1.0));
      b.lo = glm::min(b.lo, w);
      b.hi = glm::max(b.hi, w);
    }
  }
  return b;
}

}  // namespace

GltfImport importGltf(Scene& scene, const fs::path& file, int parentNode,
                      const GltfImportOptions& options) {
  return Importer(scene, file, options).run(parentNode);
}

Scene loadGltfScene(const fs::path& file, const SceneLoadOptions& options) {
  Scene scene;
  scene.name = file.stem().string();
  limits::checkName(scene.name, fmt::format("{}: the file name (the scene's name)", file.string()));
  scene.description = fmt::format("glTF {}", file.filename().string());
  scene.source = file;
  scene.resolution = ivec2(640, 360);
  Node root;
  root.name = scene.name;
  const int rootNode = scene.addNode(std::move(root));
  GltfImportOptions gltf;
  gltf.allowOutsideAssets = options.allowOutsideAssets;
  const GltfImport import = importGltf(scene, file, rootNode, gltf);
  if (import.instances == 0) {
    throw makeError("{}: the glTF scene has no triangle meshes", file.string());
  }

  const double t = scene.shutter.center;
  const Bounds box = worldBounds(scene, t);
  const dvec3 center = 0.5 * (box.lo + box.hi);
  const double radius = 0.5 * glm::length(box.hi - box.lo);
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw makeError("{}: the meshes have no extent at t = {} (bounding radius {})", file.string(),
                    t, radius);
  }

  if (!import.cameras.empty()) {
    const GltfCamera& c = import.cameras.front();
    scene.camera = Camera{c.fovYDegrees, c.nearPlane, c.farPlane, c.node};
  } else {
    // Look at the box center from the +y/+z diagonal, far enough that the bounding sphere fits
    // the vertical field of view (the 16:9 frame is wider than tall, so vertical is the limit).
    const double fov = 45.0;
    const double distance = radius / std::sin(0.5 * fov * kPi / 180.0);
    const dvec3 back = glm::normalize(dvec3(0.0, 1.0, 1.0));  // camera +z, away from the view
    const dvec3 right = glm::normalize(glm::cross(dvec3(0.0, 1.0, 0.0), back));
    const dvec3 up = glm::cross(back, right);
    Node cameraNode;
    cameraNode.name = "camera";
    cameraNode.track.rest.translation = center + distance * back;
    cameraNode.track.rest.rotation = glm::normalize(glm::quat_cast(glm::dmat3(right, up, back)));
    scene.camera.node = scene.addNode(std::move(cameraNode));
    scene.camera.fovYDegrees = fov;
    scene.camera.nearPlane = 0.5 * (distance - radius);
    scene.camera.farPlane = 2.0 * (distance + radius);
    scene.notes.push_back(fmt::format(
        "no camera in the glTF: framed automatically (vertical fov {} deg, from the +y+z diagonal of "
        "the bounding box, {:.4g} m from its center)",
        fov, distance));
  }

  scene.effects.ambientOcclusion = true;
  // Motion blur only when something moves over the shutter: a still file would be "blurred" to
  // itself and score a meaningless 0.
  scene.effects.motionBlur = scene.hasMotion();
  if (!scene.effects.motionBlur) scene.notes.push_back("nothing moves over the shutter: motion blur not planned");
  scene.effects.aoRadii = {0.1 * radius};
  scene.lighting.ambient = 0.3;
  scene.lighting.strength = 0.7;
  scene.lighting.toLight = glm::normalize(dvec3(0.3, 1.0, 0.5));
  limits::checkSceneMagnitudes(scene, file.string());
  return scene;
}

}  // namespace fxt
