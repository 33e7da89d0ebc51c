// read_triangles_with_assimp(): see assimp_reader.h.
#include "server/import_worker/assimp_reader.h"

#include <assimp/BaseImporter.h>
#include <assimp/MemoryIOWrapper.h>
#include <assimp/config.h>
#include <assimp/importerdesc.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/LogStream.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cstring>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "core/common/errors.h"
#include "server/import_worker/gltf_bounds.h"

namespace quadgrasp {
namespace {

// Serves one buffer under one name; everything else does not exist. The base class's
// directory helpers call mkdir/chdir/remove on the real file system: refuse them too.
class MemoryOnlyIOSystem : public Assimp::IOSystem {
 public:
  MemoryOnlyIOSystem(std::string name, std::string_view bytes)
      : name_(std::move(name)), bytes_(bytes) {}

  bool Exists(const char* file) const override { return file && name_ == file; }
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (!Exists(file) || !mode || mode[0] != 'r') return nullptr;
    return new Assimp::MemoryIOStream(reinterpret_cast<const uint8_t*>(bytes_.data()),
                                      bytes_.size(), /*own=*/false);
  }
  void Close(Assimp::IOStream* stream) override { delete stream; }
  bool ComparePaths(const char* a, const char* b) const override {
    return a && b && std::strcmp(a, b) == 0;
  }
  bool CreateDirectory(const std::string&) override { return false; }
  bool ChangeDirectory(const std::string&) override { return false; }
  bool DeleteFile(const std::string&) override { return false; }

 private:
  std::string name_;
  std::string_view bytes_;
};

bool lists_extension(const char* extensions, std::string_view ext) {
  std::string_view all = extensions ? extensions : "";
  while (!all.empty()) {
    const size_t end = std::min(all.find(' '), all.size());
    if (all.substr(0, end) == ext) return true;
    all.remove_prefix(std::min(end + 1, all.size()));
  }
  return false;
}

// Keeps only the loaders that claim `ext`: otherwise assimp falls back to sniffing the
// bytes with every loader it has, and a file sent as STL could end up in the 3DS or
// X parser.
void keep_only_loaders_for(Assimp::Importer& importer, std::string_view ext) {
  for (size_t i = importer.GetImporterCount(); i-- > 0;) {
    const aiImporterDesc* desc = importer.GetImporterInfo(i);
    if (desc && lists_extension(desc->mFileExtensions, ext)) continue;
    Assimp::BaseImporter* loader = importer.GetImporter(i);
    importer.UnregisterLoader(loader);
    delete loader;  // UnregisterLoader hands ownership back
  }
}

// assimp 5.2 misreads a binary PLY whose first body byte is '\n' (0x0a, e.g. a
// little-endian float -0.01f starts with it): that byte is taken for the end of the
// "end_header" line and every value after it shifts (measured: of all 256 first bytes
// only 0x0a fails, and never after "end_header\r\n"). So such a header gets a "\r".
std::string_view end_header_with_cr(std::string_view bytes, std::string& storage) {
  if (bytes.substr(0, 3) != "ply") return bytes;
  const size_t at = bytes.find("\nend_header\n");
  if (at == std::string_view::npos || at + 12 >= bytes.size() || bytes[at + 12] != '\n')
    return bytes;
  const std::string_view format = bytes.substr(0, at);
  if (format.find("format binary_") == std::string_view::npos) return bytes;
  storage.reserve(bytes.size() + 1);
  storage.append(bytes.substr(0, at + 11)).append("\r").append(bytes.substr(at + 11));
  return storage;
}

// assimp repairs some damage silently, logging only a line: a glTF face with an index
// out of range is dropped, an OFF index out of range is clamped to the last vertex, an
// OFF or STL file that ends early is read as far as it goes. Those lines make the
// import fail here. (assimp logs harmless things as errors too, e.g. a missing .mtl,
// so the logged severity alone cannot decide.)
constexpr const char* kDamageReports[] = {
    "out-of-range",                // glTF2: "Some faces had out-of-range indices. ..."
    "out of range",                // OFF: "Vertex index is out of range"
    "in the header is incorrect",  // OFF: vertex / face counts
    "unexpected EOF",              // STL
    "is not yet complete",         // STL: a facet cut short
    "more than 3 vertices",        // STL
};

class DamageCollector : public Assimp::LogStream {
 public:
  explicit DamageCollector(std::string* first) : first_(first) {}
  void write(const char* message) override {
    if (!first_->empty() || !message) return;
    for (const char* report : kDamageReports)
      if (std::strstr(message, report)) {
        std::string_view m = message;
        if (const size_t colon = m.find(": "); colon != std::string_view::npos && colon < 12)
          m.remove_prefix(colon + 2);  // "Warn,  T0: "
        while (!m.empty() && (m.back() == '\n' || m.back() == '\r')) m.remove_suffix(1);
        first_->assign(m);
        return;
      }
  }

 private:
  std::string* first_;
};

// assimp's logger is one global object: install ours for one import.
class ScopedDamageLog {
 public:
  explicit ScopedDamageLog(std::string* first) {
    // No name and no default streams: the default logger would write AssimpLog.txt.
    Assimp::DefaultLogger::create(nullptr, Assimp::Logger::NORMAL, 0);
    Assimp::DefaultLogger::get()->attachStream(new DamageCollector(first),  // logger owns it
                                               Assimp::Logger::Warn | Assimp::Logger::Err);
  }
  ~ScopedDamageLog() { Assimp::DefaultLogger::kill(); }
  ScopedDamageLog(const ScopedDamageLog&) = delete;
  ScopedDamageLog& operator=(const ScopedDamageLog&) = delete;
};

struct Instance {
  const aiMesh* mesh;
  Eigen::Affine3d X_ON;  // node frame N in the object frame O
  bool mirrored;
};

Eigen::Affine3d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return Eigen::Affine3d(e);
}

bool is_triangle(const aiMesh& mesh, const aiFace& face) {
  if (face.mNumIndices != 3 || !face.mIndices) return false;
  for (int k = 0; k < 3; ++k)
    if (face.mIndices[k] >= mesh.mNumVertices)
      throw InputError(InputErrorKind::malformed,
                       "a face refers to a vertex the mesh does not have");
  return true;
}

// Every (mesh, transform) the node tree places, walked without recursion: a hostile
// glTF can nest nodes deeper than the stack.
std::vector<Instance> placed_meshes(const aiScene& scene) {
  constexpr size_t kMaxNodes = 1'000'000;
  std::vector<Instance> out;
  std::vector<std::pair<const aiNode*, Eigen::Affine3d>> stack;
  if (scene.mRootNode)
    stack.emplace_back(scene.mRootNode, to_eigen(scene.mRootNode->mTransformation));
  size_t visited = 0;
  while (!stack.empty()) {
    if (++visited > kMaxNodes)
      throw InputError(InputErrorKind::malformed, "the scene has more than a million nodes");
    auto [node, X_ON] = stack.back();
    stack.pop_back();
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      if (!node->mMeshes || node->mMeshes[i] >= scene.mNumMeshes ||
          !scene.mMeshes[node->mMeshes[i]])
        throw InputError(InputErrorKind::malformed, "a node refers to a missing mesh");
      const aiMesh* mesh = scene.mMeshes[node->mMeshes[i]];
      if (mesh->mNumVertices && !mesh->mVertices) continue;
      out.push_back({mesh, X_ON, X_ON.linear().determinant() < 0});
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c)
      if (node->mChildren && node->mChildren[c])
        stack.emplace_back(node->mChildren[c],
                           X_ON * to_eigen(node->mChildren[c]->mTransformation));
  }
  return out;
}

}  // namespace

void read_triangles_with_assimp(std::string_view bytes, MeshFormat format, size_t max_triangles,
                                const std::function<void(size_t total)>& on_total,
                                const TriangleBatchSink& on_batch) {
  std::string patched;
  if (format == MeshFormat::ply) bytes = end_header_with_cr(bytes, patched);
  const std::string ext(to_string(format));
  // Shaped like assimp's own name for memory buffers ("$$$___magic___$$$.ext"): the
  // extension picks the loader, and no real file is likely to be called that.
  const std::string name = "$$$quadgrasp$$$." + ext;

  Assimp::Importer importer;
  importer.SetIOHandler(new MemoryOnlyIOSystem(name, bytes));  // importer owns it
  keep_only_loaders_for(importer, ext);
  // Drop points and lines instead of failing on them; we only use triangles.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Area checking deletes every face of a small object in metres (DESIGN §1.1). We do
  // not run FindDegenerates, but keep the setting right should someone add it.
  importer.SetPropertyBool(AI_CONFIG_PP_FD_CHECKAREA, false);

  // What assimp's glTF loader reads out of bounds on (gltf_bounds.h).
  if (format == MeshFormat::glb) check_glb_bounds(bytes);

  // No JoinIdenticalVertices: canonical_mesh() welds by exact position.
  std::string damage;
  const aiScene* scene;
  {
    ScopedDamageLog log(&damage);
    scene = importer.ReadFile(
        name, aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_SortByPType);
  }
  if (scene && !damage.empty()) throw InputError(InputErrorKind::malformed, damage);
  if (!scene) {
    if (const std::exception_ptr& e = importer.GetException()) {
      try {
        std::rethrow_exception(e);
      } catch (const std::bad_alloc&) {
        throw;
      } catch (...) {
      }
    }
    std::string why = importer.GetErrorString();
    if (why.find("bad_alloc") != std::string::npos) throw std::bad_alloc();
    if (why.empty()) why = "assimp could not read it";
    throw InputError(InputErrorKind::malformed, why);
  }

  const std::vector<Instance> instances = placed_meshes(*scene);
  size_t total = 0;
  for (const Instance& in : instances)
    for (unsigned f = 0; f < in.mesh->mNumFaces; ++f)
      if (in.mesh->mFaces && is_triangle(*in.mesh, in.mesh->mFaces[f])) ++total;
  if (total == 0)
    throw InputError(InputErrorKind::malformed,
                     "the file holds no triangles (nothing, or only points and lines)");
  if (total > max_triangles)
    throw InputError(InputErrorKind::too_large, "the file holds " + std::to_string(total) +
                                                    " triangles; the limit is " +
                                                    std::to_string(max_triangles));
  constexpr size_t kBatch = 4096;
  std::vector<double> batch(9 * kBatch);  // before on_total: nothing throws after it
  on_total(total);

  size_t in_batch = 0;
  for (const Instance& in : instances) {
    const aiMesh& mesh = *in.mesh;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (!is_triangle(mesh, face)) continue;
      static constexpr unsigned kKeep[3] = {0, 1, 2}, kSwap[3] = {0, 2, 1};
      const unsigned* order = in.mirrored ? kSwap : kKeep;
      for (int k = 0; k < 3; ++k) {
        const aiVector3D& v = mesh.mVertices[face.mIndices[order[k]]];
        const Eigen::Vector3d p_N(v.x, v.y, v.z);
        // A non-finite coordinate passes as the file has it, for the refusal to name:
        // through the transform it would make all three NaN.
        const Eigen::Vector3d p_O = p_N.allFinite() ? Eigen::Vector3d(in.X_ON * p_N) : p_N;
        std::memcpy(&batch[9 * in_batch + 3 * k], p_O.data(), 3 * sizeof(double));
      }
      if (++in_batch == kBatch) {
        on_batch(batch.data(), in_batch);
        in_batch = 0;
      }
    }
  }
  if (in_batch) on_batch(batch.data(), in_batch);
}

}  // namespace quadgrasp
