#include "server/accept.h"

#include <cctype>
#include <charconv>

namespace tpps::server {

namespace {
std::string trim_lower(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t')) --e;
  std::string out(s.substr(b, e - b));
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// RFC 9110 §12.4.2: qvalue = ( "0" [ "." 0*3DIGIT ] ) / ( "1" [ "." 0*3("0") ] ).
std::optional<double> qvalue(std::string_view text) {
  if (text.empty() || text.size() > 5 || (text[0] != '0' && text[0] != '1')) return std::nullopt;
  if (text.size() > 1 && text[1] != '.') return std::nullopt;
  for (std::size_t i = 2; i < text.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) return std::nullopt;
  double q = 0;
  std::from_chars(text.data(), text.data() + text.size(), q);
  if (q > 1.0) return std::nullopt;
  return q;
}

bool token(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || std::string_view("!#$%&'*+-.^_`|~").find(c) != std::string_view::npos))
      return false;
  return true;
}
}  // namespace

std::vector<MediaRange> parse_accept(std::string_view header) {
  std::vector<MediaRange> out;
  std::size_t start = 0;
  while (start <= header.size()) {
    const std::size_t comma = std::min(header.find(',', start), header.size());
    const std::string_view element = header.substr(start, comma - start);
    start = comma + 1;
    std::size_t semi = std::min(element.find(';'), element.size());
    const std::string range = trim_lower(element.substr(0, semi));
    const std::size_t slash = range.find('/');
    if (slash == std::string::npos) continue;
    MediaRange m{range.substr(0, slash), range.substr(slash + 1), {}, 1.0};
    if (!token(m.type) || !token(m.subtype) || (m.type == "*" && m.subtype != "*")) continue;
    bool valid = true, after_q = false;
    while (semi < element.size() && valid) {
      const std::size_t next = std::min(element.find(';', semi + 1), element.size());
      const std::string param = trim_lower(element.substr(semi + 1, next - semi - 1));
      semi = next;
      if (param.empty() || after_q) continue;  // accept-ext after q is ignored
      if (param.rfind("q=", 0) == 0) {
        const auto q = qvalue(param.substr(2));
        valid = q.has_value();
        if (valid) m.q = *q, after_q = true;
      } else {
        m.parameters.push_back(param);
      }
    }
    if (valid) out.push_back(std::move(m));
    if (comma == header.size()) break;
  }
  return out;
}

double quality(const std::vector<MediaRange>& ranges, std::string_view media_type) {
  const std::size_t slash = media_type.find('/');
  const std::string type = trim_lower(media_type.substr(0, slash)), subtype = trim_lower(media_type.substr(slash + 1));
  int best_specificity = -1;
  double q = 0.0;
  for (const MediaRange& r : ranges) {
    if (!r.parameters.empty()) continue;  // our types have no parameters
    int specificity;
    if (r.type == type && r.subtype == subtype) specificity = 2;
    else if (r.type == type && r.subtype == "*") specificity = 1;
    else if (r.type == "*" && r.subtype == "*") specificity = 0;
    else continue;
    if (specificity > best_specificity) best_specificity = specificity, q = r.q;
  }
  return q;
}

std::optional<std::string> negotiate(const std::optional<std::string>& accept, const std::vector<std::string>& available) {
  if (available.empty()) return std::nullopt;
  if (!accept) return available.front();
  const std::vector<MediaRange> ranges = parse_accept(*accept);
  if (ranges.empty()) return available.front();
  std::optional<std::string> best;
  double best_q = 0.0;
  for (const std::string& type : available) {
    const double q = quality(ranges, type);
    if (q > best_q) best_q = q, best = type;
  }
  return best;
}

}  // namespace tpps::server
