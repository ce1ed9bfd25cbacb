// `tpps serve`: the HTTP render service (api.md, HTTP) until SIGTERM/SIGINT.
#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/env_flags.h"
#include "renderer/core/error.h"
#include "server/http_server.h"

namespace tpps::cli {

namespace {
struct ServeArgs {
  server::ServerOptions options;
  std::string backend;
};

// SIGTERM/SIGINT go through a process-wide handler into a pipe, so the signal is caught
// whichever thread the kernel picks (a thread started by a library before the mask was
// set would otherwise take the default action and kill the process mid-answer).
int g_stop_pipe[2] = {-1, -1};

void on_stop_signal(int signal_number) {
  const unsigned char byte = static_cast<unsigned char>(signal_number);
  [[maybe_unused]] ssize_t n = ::write(g_stop_pipe[1], &byte, 1);
}

int wait_for_stop_signal() {
  unsigned char byte = 0;
  for (;;) {
    ssize_t n = ::read(g_stop_pipe[0], &byte, 1);
    if (n == 1) return byte;
    if (n < 0 && errno == EINTR) continue;
    return SIGTERM;
  }
}

int run_serve(ServeArgs& a) {
  a.options.platform = backend_options(a.backend);
  a.options.log = &std::cerr;
  if (::pipe(g_stop_pipe) != 0) throw InternalError("cannot create the stop-signal pipe");
  struct sigaction action = {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  ::sigaction(SIGTERM, &action, nullptr);
  ::sigaction(SIGINT, &action, nullptr);
  ::signal(SIGPIPE, SIG_IGN);  // a client that hangs up must not end the process

  server::HttpServer http(a.options);
  const int port = http.bind();
  http.start();
  const std::string url = "http://" + (a.options.host.find(':') != std::string::npos ? "[" + a.options.host + "]" : a.options.host) +
                          ":" + std::to_string(port) + "/";
  std::cout << "tpps serve: listening on " << url << std::endl;
  // On stderr with the request lines, each message one whole line (HttpServer::log_message):
  // written piece by piece, a request's JSON line could land inside it.
  if (http.wait_ready(std::chrono::seconds(30)))
    http.log_message("tpps serve: GL context ready (" + http.service().device()->backend() + ", " +
                     http.service().device()->renderer() + ")");
  else
    http.log_message("tpps serve: error: no GL context: " + http.service().device_error() +
                     "; /healthz and renders answer 503");
  const int signal_number = wait_for_stop_signal();
  http.log_message(std::string("tpps serve: ") + (signal_number == SIGINT ? "SIGINT" : "SIGTERM") +
                   ": no longer accepting; finishing queued jobs");
  http.stop();
  http.log_message("tpps serve: stopped");
  return kExitOk;
}
}  // namespace

static void register_serve(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ServeArgs>();
  server::ServerOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand(
      "serve", "Run the HTTP render service: POST /v1/render, /v1/intersect; GET /, /v1/presets, /healthz, /metrics.\n"
               "Every flag --foo-bar may come from the environment variable TPPS_FOO_BAR instead (the\n"
               "command line wins; a malformed value is an error naming the variable); --backend's\n"
               "variable is TPPS_GL_BACKEND, as for every command.\n"
               "  tpps serve --port 8080\n"
               "  TPPS_PORT=8080 TPPS_THREADS=64 tpps serve\n"
               "  curl -s --json @examples/tetrahedron.json http://127.0.0.1:8080/v1/render -o out.png");
  cmd->add_option("--host", o.host, "address to listen on")->default_val(o.host);
  cmd->add_option("--port", o.port, "TCP port; 0 picks a free one (the URL is printed)")
      ->default_val(o.port)->check(CLI::Range(0, 65535));
  cmd->add_option("--queue", o.queue, "jobs that may wait for the render thread; beyond it 503 + Retry-After")
      ->default_val(o.queue)->check(CLI::Range(1, 100000));
  cmd->add_option("--deadline-ms", o.deadline_ms, "default deadline per job (queue wait + render); past it 504")
      ->default_val(o.deadline_ms)->check(CLI::Range(1, 3600000));
  cmd->add_option("--max-deadline-ms", o.max_deadline_ms, "the most a request may ask for with X-Deadline-Ms")
      ->default_val(o.max_deadline_ms)->check(CLI::Range(1, 3600000));
  cmd->add_option("--max-body", o.max_body, "largest request body in bytes once decoded (gzip, chunks); beyond it 413")
      ->default_val(o.max_body)->check(CLI::Range(std::size_t{64}, std::size_t{1} << 30));
  cmd->add_option("--max-pixels", o.max_pixels, "largest width*height (and intersect segment count); beyond it 422")
      ->default_val(o.max_pixels)->check(CLI::Range(1LL, 1LL << 24));
  cmd->add_option("--threads", o.threads,
                  "connections served at once, a thread each, started on demand (more wait for one)")
      ->default_val(o.threads)->check(CLI::Range(2, 4096));
  cmd->add_option("--max-client-connections", o.connections_per_client,
                  "connections one client address may keep waiting for a request; past it its oldest is closed")
      ->default_val(o.connections_per_client)->check(CLI::Range(std::size_t{1}, std::size_t{100000}));
  auto add_ms = [cmd](const char* flag, std::chrono::milliseconds& value, const char* what) {
    auto ms = std::make_shared<long long>(value.count());
    cmd->add_option_function<long long>(flag, [&value](long long v) { value = std::chrono::milliseconds(v); }, what)
        ->default_val(*ms)->check(CLI::Range(1LL, 3600000LL));
  };
  add_ms("--idle-timeout-ms", o.limits.idle_timeout, "a connection's wait for the next request; then it is closed");
  add_ms("--header-timeout-ms", o.limits.header_timeout, "first byte to end of headers; past it 408 and close");
  add_ms("--body-timeout-ms", o.limits.body_timeout, "end of headers to end of body; past it 408 and close");
  cmd->add_option("--max-header-bytes", o.limits.max_header_bytes, "request line + headers; beyond it 431 and close")
      ->default_val(o.limits.max_header_bytes)->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 24));
  cmd->add_option("--max-headers", o.limits.max_header_lines, "header lines per request; beyond it 431 and close")
      ->default_val(o.limits.max_header_lines)->check(CLI::Range(std::size_t{8}, std::size_t{100000}));
  cmd->add_option("--cors-origin", o.cors_origins,
                  "an origin whose pages may call the API (e.g. http://localhost:3000; '*' for any); repeatable or "
                  "comma-separated; default: none")
      ->take_all()
      ->delimiter(',');
  add_backend_option(*cmd, args->backend);
  add_env_names(*cmd, {"backend"});
  cmd->callback([args, &exit_code] { exit_code = guarded("serve", [&] { return run_serve(*args); }); });
}

TPPS_REGISTER_COMMAND(30, register_serve);

}  // namespace tpps::cli
