#include "renderer/mesh/mesh_glb.h"

#include <cstdint>
#include <cstring>
#include <limits>

#include <nlohmann/json.hpp>

namespace tpps {

namespace {
template <class T>
void put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // the build targets are little-endian, as GLB is
  s.append(b, sizeof(T));
}

constexpr std::uint32_t kMagic = 0x46546C67;      // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
constexpr int kFloat = 5126, kUnsignedInt = 5125, kTriangles = 4;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
}  // namespace

std::string encode_glb(const Mesh& mesh) {
  using nlohmann::json;
  // BIN chunk: positions (12 bytes a vertex), then indices (4-byte aligned already).
  std::string bin;
  bin.reserve(mesh.vertices.size() * 12 + mesh.triangles.size() * 12);
  float lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::numeric_limits<float>::infinity();
    hi[k] = -std::numeric_limits<float>::infinity();
  }
  for (const auto& p : mesh.vertices)
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(p[k]);
      lo[k] = f < lo[k] ? f : lo[k];
      hi[k] = f > hi[k] ? f : hi[k];
      put<float>(bin, f);
    }
  const std::size_t positions_bytes = bin.size();
  for (const auto& t : mesh.triangles)
    for (std::uint32_t i : t) put<std::uint32_t>(bin, i);
  const std::size_t indices_bytes = bin.size() - positions_bytes;

  json doc = {{"asset", {{"version", "2.0"}, {"generator", "tpps mesh"}}}, {"scene", 0}};
  if (mesh.triangles.empty()) {
    doc["scenes"] = json::array({json::object()});
  } else {
    // min/max as the exact float32 values widened to double (nlohmann writes them so they
    // read back identical): validators compare them with the data bit for bit.
    json min = json::array(), max = json::array();
    for (int k = 0; k < 3; ++k) {
      min.push_back(static_cast<double>(lo[k]));
      max.push_back(static_cast<double>(hi[k]));
    }
    doc["scenes"] = json::array({{{"nodes", {0}}}});
    doc["nodes"] = json::array({{{"mesh", 0}, {"name", "tpps solids"}}});
    doc["meshes"] = json::array(
        {{{"primitives", json::array({{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"mode", kTriangles}}})}}});
    doc["buffers"] = json::array({{{"byteLength", bin.size()}}});
    doc["bufferViews"] = json::array(
        {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", positions_bytes}, {"target", kArrayBuffer}},
         {{"buffer", 0}, {"byteOffset", positions_bytes}, {"byteLength", indices_bytes}, {"target", kElementArrayBuffer}}});
    doc["accessors"] = json::array(
        {{{"bufferView", 0}, {"componentType", kFloat}, {"count", mesh.vertices.size()}, {"type", "VEC3"},
          {"min", min}, {"max", max}},
         {{"bufferView", 1}, {"componentType", kUnsignedInt}, {"count", 3 * mesh.triangles.size()}, {"type", "SCALAR"}}});
  }
  std::string text = doc.dump();
  text.resize((text.size() + 3) / 4 * 4, ' ');  // chunks are 4-byte aligned: JSON pads with spaces,
  bin.resize((bin.size() + 3) / 4 * 4, '\0');   // BIN with zeros

  std::string s;
  const bool has_bin = !mesh.triangles.empty();
  const std::size_t length = 12 + 8 + text.size() + (has_bin ? 8 + bin.size() : 0);
  s.reserve(length);
  put<std::uint32_t>(s, kMagic);
  put<std::uint32_t>(s, 2);
  put<std::uint32_t>(s, static_cast<std::uint32_t>(length));
  put<std::uint32_t>(s, static_cast<std::uint32_t>(text.size()));
  put<std::uint32_t>(s, kChunkJson);
  s += text;
  if (has_bin) {
    put<std::uint32_t>(s, static_cast<std::uint32_t>(bin.size()));
    put<std::uint32_t>(s, kChunkBin);
    s += bin;
  }
  return s;
}

}  // namespace tpps
