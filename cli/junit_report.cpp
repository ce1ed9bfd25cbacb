#include "cli/junit_report.h"

#include <cstdio>

namespace tpps::cli {

namespace {
// Length of the valid UTF-8 sequence at s[i] (1..4), or 0 when it is not one (overlong,
// surrogate, beyond U+10FFFF, truncated).
std::size_t utf8_length(const std::string& s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  std::size_t n = 0;
  unsigned cp = 0;
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) n = 2, cp = c & 0x1F;
  else if (c >= 0xE0 && c <= 0xEF) n = 3, cp = c & 0x0F;
  else if (c >= 0xF0 && c <= 0xF4) n = 4, cp = c & 0x07;
  else return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3F);
  }
  if ((n == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) || (n == 4 && (cp < 0x10000 || cp > 0x10FFFF)))
    return 0;
  return n;
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", s < 0 ? 0.0 : s);
  return buf;
}

std::string attr(const char* name, const std::string& value) {
  return std::string(" ") + name + "=\"" + xml_escape(value) + "\"";
}
}  // namespace

std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const std::size_t n = utf8_length(s, i);
    if (n == 0) {
      out += "\xEF\xBF\xBD";  // U+FFFD
      ++i;
      continue;
    }
    if (n > 1) {
      out.append(s, i, n);
    } else if (c == '&') {
      out += "&amp;";
    } else if (c == '<') {
      out += "&lt;";
    } else if (c == '>') {
      out += "&gt;";
    } else if (c == '"') {
      out += "&quot;";
    } else if (c == '\'') {
      out += "&apos;";
    } else if (c == '\n' || c == '\t') {
      out += c == '\n' ? "&#10;" : "&#9;";  // kept in attributes too
    } else if (c < 0x20 || c == 0x7F) {
      out += "\xEF\xBF\xBD";  // control characters are not allowed in XML 1.0
    } else {
      out += static_cast<char>(c);
    }
    i += n;
  }
  return out;
}

std::string junit_xml(const JUnitSuite& suite) {
  std::size_t failures = 0, errors = 0;
  for (const JUnitCase& c : suite.cases) {
    failures += c.outcome == JUnitCase::Outcome::Failure;
    errors += c.outcome == JUnitCase::Outcome::Error;
  }
  const std::string counts = attr("tests", std::to_string(suite.cases.size())) +
                             attr("failures", std::to_string(failures)) + attr("errors", std::to_string(errors));
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuites" + attr("name", suite.name) + counts + attr("time", seconds(suite.time_s)) + ">\n";
  x += "  <testsuite" + attr("name", suite.name) + counts + attr("skipped", "0") + attr("time", seconds(suite.time_s)) +
       attr("timestamp", suite.timestamp) + ">\n";
  if (!suite.properties.empty()) {
    x += "    <properties>\n";
    for (const auto& [name, value] : suite.properties)
      x += "      <property" + attr("name", name) + attr("value", value) + "/>\n";
    x += "    </properties>\n";
  }
  for (const JUnitCase& c : suite.cases) {
    x += "    <testcase" + attr("name", c.name) + attr("classname", c.classname) +
         (c.file.empty() ? "" : attr("file", c.file)) + attr("time", seconds(c.time_s));
    if (c.outcome == JUnitCase::Outcome::Passed) {
      x += "/>\n";
      continue;
    }
    const char* tag = c.outcome == JUnitCase::Outcome::Failure ? "failure" : "error";
    x += ">\n      <" + std::string(tag) + attr("message", c.message) + attr("type", c.type) + ">" +
         xml_escape(c.detail) + "</" + tag + ">\n    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

}  // namespace tpps::cli
