#include "renderer/scene/json_text.h"

#include <set>
#include <string>
#include <vector>

#include "renderer/core/error.h"
#include "renderer/scene/json_fields.h"

namespace tpps {

namespace {

using nlohmann::json;

// nlohmann's message without its "[json.exception…] " prefix and "; last read: '…'" tail
// (the tail repeats input bytes: possibly invalid UTF-8, possibly a secret file's contents).
std::string describe_parse_error(const json::exception& e) {
  std::string what = e.what();
  if (auto close = what.find("] "); what.rfind("[json.exception", 0) == 0 && close != std::string::npos)
    what.erase(0, close + 2);
  if (auto tail = what.find("; last read:"); tail != std::string::npos) what.erase(tail);
  return what;
}

// A SAX handler that builds the value through nlohmann's own DOM builder and checks depth
// and key uniqueness on the way, keeping the JSON path of the container being filled.
class StrictBuilder {
 public:
  explicit StrictBuilder(json& out) : dom_(out, /*allow_exceptions=*/true) {}

  bool null() { return value(), dom_.null(); }
  bool boolean(bool v) { return value(), dom_.boolean(v); }
  bool number_integer(json::number_integer_t v) { return value(), dom_.number_integer(v); }
  bool number_unsigned(json::number_unsigned_t v) { return value(), dom_.number_unsigned(v); }
  bool number_float(json::number_float_t v, const json::string_t& s) { return value(), dom_.number_float(v, s); }
  bool string(json::string_t& v) { return value(), dom_.string(v); }
  bool binary(json::binary_t& v) { return value(), dom_.binary(v); }

  bool start_object(std::size_t n) { return open(true), dom_.start_object(n); }
  bool end_object() { return close(), dom_.end_object(); }
  bool start_array(std::size_t n) { return open(false), dom_.start_array(n); }
  bool end_array() { return close(), dom_.end_array(); }

  bool key(json::string_t& k) {
    Frame& f = frames_.back();
    if (!f.keys.insert(k).second)
      throw UserError(json_fields::join(f.path, k), "duplicate key (each key may appear once in an object)",
                      "invalid_json");
    f.key = k;
    return dom_.key(k);
  }

  bool parse_error(std::size_t byte, const std::string& /*last_token*/, const nlohmann::detail::exception& e) {
    throw UserError("", "invalid JSON at byte " + std::to_string(byte) + ": " + describe_parse_error(e),
                    "invalid_json");
  }

 private:
  struct Frame {
    bool object;
    std::string path, key;
    std::size_t index = 0;
    std::set<std::string> keys;
  };

  // The path of the value that starts now; advances the array index.
  std::string next_path() {
    if (frames_.empty()) return "";
    Frame& f = frames_.back();
    if (f.object) return json_fields::join(f.path, f.key);
    return json_fields::join(f.path, f.index++);
  }
  void value() { next_path(); }
  void open(bool object) {
    std::string path = next_path();
    if (frames_.size() >= kMaxJsonDepth)
      throw UserError(path, "nested deeper than " + std::to_string(kMaxJsonDepth) + " arrays/objects", "invalid_json");
    frames_.push_back(Frame{object, std::move(path), {}, 0, {}});
  }
  void close() { frames_.pop_back(); }

  nlohmann::detail::json_sax_dom_parser<json> dom_;
  std::vector<Frame> frames_;
};

}  // namespace

json parse_json_text(std::string_view text) {
  json out;
  StrictBuilder builder(out);
  try {
    json::sax_parse(text.begin(), text.end(), &builder);
  } catch (const UserError&) {
    throw;
  } catch (const json::exception& e) {  // e.g. out_of_range for 1e400
    throw UserError("", "invalid JSON: " + describe_parse_error(e), "invalid_json");
  }
  return out;
}

}  // namespace tpps
