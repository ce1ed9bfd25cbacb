#pragma once
// JUnit XML, the test report every CI system reads (GitLab, Jenkins, GitHub test reporters):
// `tpps golden --junit FILE` writes one <testcase> per golden scene.
#include <string>
#include <utility>
#include <vector>

namespace tpps::cli {

/// One test case: passed, failed (a check did not pass) or an error (it could not be run).
struct JUnitCase {
  enum class Outcome { Passed, Failure, Error };
  std::string name, classname, file;
  double time_s = 0.0;
  Outcome outcome = Outcome::Passed;
  std::string type, message, detail;  // for Failure/Error: kind, one line, longer text
};

/// A suite: its cases and properties (backend, renderer, ...).
struct JUnitSuite {
  std::string name, timestamp;  // timestamp: ISO 8601, e.g. 2024-05-01T12:00:00
  double time_s = 0.0;
  std::vector<std::pair<std::string, std::string>> properties;
  std::vector<JUnitCase> cases;
};

/// The whole document: <testsuites> around one <testsuite>, with tests/failures/errors
/// counts. Text is escaped and any byte that is not valid UTF-8 (or a control character
/// XML 1.0 forbids) is replaced, so the file always parses.
std::string junit_xml(const JUnitSuite& suite);

/// `s` as XML character data / attribute value (&<>"' escaped, invalid bytes replaced).
std::string xml_escape(const std::string& s);

}  // namespace tpps::cli
