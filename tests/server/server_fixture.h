#pragma once
// The real HttpServer, in-process on an ephemeral port, and helpers for its answers.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "server/http_server.h"

namespace tpps::server::test {

using nlohmann::json;

/// Options of the server every test talks to: a tiny queue, a small body limit.
inline ServerOptions test_options() {
  ServerOptions o;
  o.host = "127.0.0.1";
  o.port = 0;
  o.queue = 2;
  o.max_body = 64 * 1024;
  o.max_pixels = 1 << 20;
  o.deadline_ms = 20000;
  o.threads = 24;
  return o;
}

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = std::make_unique<HttpServer>(test_options());
    port_ = server_->bind();
    server_->start();
    ASSERT_TRUE(server_->wait_ready(std::chrono::seconds(30))) << server_->service().device_error();
  }
  void TearDown() override { server_.reset(); }

  std::unique_ptr<httplib::Client> client(int read_timeout_ms = 60000) const {
    auto c = std::make_unique<httplib::Client>("127.0.0.1", port_);
    c->set_read_timeout(read_timeout_ms / 1000, (read_timeout_ms % 1000) * 1000);
    c->set_connection_timeout(5, 0);
    return c;
  }
  httplib::Result post(const std::string& path, const std::string& body, const httplib::Headers& headers = {},
                       const char* content_type = "application/json") const {
    return client()->Post(path.c_str(), headers, body, content_type);
  }
  httplib::Result get(const std::string& path) const { return client()->Get(path.c_str()); }

  std::unique_ptr<HttpServer> server_;
  int port_ = 0;
};

/// The paper's tetrahedron at a small size (fast on llvmpipe).
inline json small_scene(int width = 64, int height = 48, double theta = 2.0) {
  return {{"solids",
           {{{"preset", "tetrahedron"},
             {"points", {{"A", {0, 0, 0}}, {"B", {3, 5, 0}}, {"C", {8, 3, 0}}, {"D", {4, 2, 7}}}}}}},
          {"camera", {{"orbit", {{"theta", theta}, {"phi", 1.2}, {"radius", 13}}}}},
          {"image", {{"width", width}, {"height", height}, {"format", "png"}}}};
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Decoded image facts (width 0 when the bytes do not decode).
struct Decoded {
  int width = 0, height = 0, channels = 0;
  std::vector<std::string> channel_names;
  std::vector<float> pixels;
};

inline Decoded decode(const std::string& bytes, const char* fake_name) {
  Decoded d;
  OIIO::Filesystem::IOMemReader reader(const_cast<char*>(bytes.data()), bytes.size());
  auto in = OIIO::ImageInput::open(fake_name, nullptr, &reader);
  if (!in) return d;
  const OIIO::ImageSpec& spec = in->spec();
  d.pixels.resize(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, d.pixels.data())) return d;
  d.width = spec.width;
  d.height = spec.height;
  d.channels = spec.nchannels;
  d.channel_names.assign(spec.channelnames.begin(), spec.channelnames.end());
  return d;
}

/// The error object of a JSON error answer (null when the body is not one).
inline json error_of(const httplib::Result& r) {
  if (!r) return nullptr;
  json body = json::parse(r->body, nullptr, false);
  if (body.is_discarded() || !body.contains("error")) return nullptr;
  return body["error"];
}

}  // namespace tpps::server::test
