#include "server/process_metrics.h"

#include <dirent.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

namespace tpps::server {

namespace {
std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

void gauge(std::string& out, const char* name, const char* type, const char* help, double value) {
  out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " " + type + "\n" + name + " " +
         number(value) + "\n";
}

// A label value with \, " and newline escaped (exposition format).
std::string label(const std::string& v) {
  std::string out;
  for (char c : v) out += c == '\\' ? "\\\\" : c == '"' ? "\\\"" : c == '\n' ? "\\n" : std::string(1, c);
  return out;
}

int open_fds() {
  int n = 0;
  if (DIR* d = ::opendir("/proc/self/fd")) {
    while (const dirent* e = ::readdir(d))
      if (e->d_name[0] != '.') ++n;
    ::closedir(d);
    --n;  // the directory stream itself
  }
  return n;
}
}  // namespace

std::string process_metrics() {
  std::string out;
  // /proc/self/stat: fields after the command name (which may hold spaces) in parentheses.
  std::ifstream stat_file("/proc/self/stat");
  std::string stat((std::istreambuf_iterator<char>(stat_file)), std::istreambuf_iterator<char>());
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return out;
  std::istringstream fields(stat.substr(close + 2));
  std::vector<std::string> f((std::istream_iterator<std::string>(fields)), std::istream_iterator<std::string>());
  if (f.size() < 22) return out;
  const double tick = static_cast<double>(::sysconf(_SC_CLK_TCK));
  const double page = static_cast<double>(::sysconf(_SC_PAGESIZE));
  // f[0] is field 3 (state): utime 14, stime 15, num_threads 20, starttime 22, vsize 23, rss 24.
  const double cpu = (std::stod(f[11]) + std::stod(f[12])) / tick;
  double boot = 0;
  std::ifstream stat_all("/proc/stat");
  for (std::string line; std::getline(stat_all, line);)
    if (line.rfind("btime ", 0) == 0) boot = std::stod(line.substr(6));
  rlimit fds{};
  ::getrlimit(RLIMIT_NOFILE, &fds);
  gauge(out, "process_cpu_seconds_total", "counter", "User and system CPU time spent in seconds.", cpu);
  gauge(out, "process_resident_memory_bytes", "gauge", "Resident memory size in bytes.", std::stod(f[21]) * page);
  gauge(out, "process_virtual_memory_bytes", "gauge", "Virtual memory size in bytes.", std::stod(f[20]));
  gauge(out, "process_open_fds", "gauge", "Number of open file descriptors.", open_fds());
  gauge(out, "process_max_fds", "gauge", "Maximum number of open file descriptors.", static_cast<double>(fds.rlim_cur));
  gauge(out, "process_start_time_seconds", "gauge", "Start time of the process since unix epoch in seconds.",
        boot + std::stod(f[19]) / tick);
  gauge(out, "process_threads", "gauge", "Number of OS threads in the process.", std::stod(f[17]));
  return out;
}

std::string build_info_metric(const std::string& renderer) {
  return "# HELP tpps_build_info The tpps version and the GL renderer it draws with.\n"
         "# TYPE tpps_build_info gauge\ntpps_build_info{version=\"" TPPS_VERSION "\",renderer=\"" + label(renderer) +
         "\"} 1\n";
}

}  // namespace tpps::server
