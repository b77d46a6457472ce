// hquad serve: the viewer (docs/SERVER.md). Serves the page's files and the
// JSON API on 127.0.0.1 until SIGINT/SIGTERM, with all of its state in a
// Session and every route in server/routes.cpp.
#include <pthread.h>
#include <signal.h>
#include <fcntl.h>
#include <spawn.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "cli.h"
#include "hquad/io/read_mesh.h"
#include "server/routes.h"
#include "server/session.h"
#include "server/static_files.h"

#include <httplib.h>  // after every hquad header (see server/routes.h)

extern char** environ;

namespace hquad_cli {
namespace {

namespace fs = std::filesystem;

struct ServeArgs {
  std::string input;
  int port = 8080;
  std::string host = "127.0.0.1";
  bool open = false;
  double max_upload_mb = 256;
  std::string web_dir;
  double weld = 1e-7;
  bool strict = false;
  bool quiet = false;
};

// `xdg-open URL` when there is one; a server without a browser still serves.
void open_browser(const std::string& url) {
  const char* argv[] = {"xdg-open", url.c_str(), nullptr};
  pid_t pid = 0;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  if (posix_spawnp(&pid, "xdg-open", &actions, nullptr, const_cast<char* const*>(argv), environ) != 0)
    std::fprintf(stderr, "hquad: serve: could not run xdg-open; open %s in a browser\n", url.c_str());
  posix_spawn_file_actions_destroy(&actions);
}

// SIGINT and SIGTERM write one byte to this pipe (write() is
// async-signal-safe); a thread reading it calls the server's stop(). No
// other code runs in the handler. Blocking the signals instead is not
// enough: threads made before main (OpenBLAS's pool) would still take them.
int g_stop_pipe[2] = {-1, -1};

extern "C" void on_stop_signal(int) {
  const int saved = errno;
  const char byte = 1;
  [[maybe_unused]] const ssize_t n = ::write(g_stop_pipe[1], &byte, 1);
  errno = saved;
}

void install_stop_handlers() {
  if (::pipe(g_stop_pipe) != 0) throw hquad::IoError("hquad serve: cannot create a pipe for its signal handler");
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A browser that closes its connection mid-answer must not kill the server.
  ::signal(SIGPIPE, SIG_IGN);
}

int run_serve(const ServeArgs& a) {
  install_stop_handlers();
  if (!(a.max_upload_mb > 0 && a.max_upload_mb <= 1 << 20))
    throw hquad::OptionError("--max-upload-mb must be a positive number of megabytes (at most 1048576)");
  server::SessionOptions so;
  so.load.weld = a.weld;
  so.load.strict = a.strict;
  so.upload_bytes = static_cast<std::size_t>(a.max_upload_mb * 1024 * 1024);
  std::error_code ec;
  std::string exe = fs::read_symlink("/proc/self/exe", ec).string();
  server::RouteOptions ro;
  ro.web_dir = server::find_web_dir(a.web_dir, exe);
  if (!a.web_dir.empty() && ro.web_dir.empty())
    throw hquad::OptionError("--web-dir " + a.web_dir + ": no index.html there");

  server::Session session(so);
  if (!a.input.empty()) {
    const std::string bytes = hquad::read_file(a.input);
    if (bytes.size() > so.upload_bytes)
      throw hquad::OptionError(a.input + ": larger than --max-upload-mb");
    session.load_mesh(bytes, a.input);
  }

  httplib::Server http;
  http.set_payload_max_length(so.upload_bytes);
  server::add_routes(http, session, ro);
  const int port = a.port == 0 ? http.bind_to_any_port(a.host) : (http.bind_to_port(a.host, a.port) ? a.port : -1);
  if (port < 0)
    throw hquad::OptionError("cannot listen on " + a.host + ":" + std::to_string(a.port) +
                             " (in use, or not an address of this machine); try --port 0 for a free port");
  const std::string host = a.host.find(':') != std::string::npos ? "[" + a.host + "]" : a.host;
  const std::string url = "http://" + host + ":" + std::to_string(port) + "/";
  std::cout << url << std::endl;  // the first line, flushed: scripts read the port from it
  if (!a.quiet) {
    std::fprintf(stderr, "hquad: serve: %s%s\n", ro.web_dir.empty() ? "no page built (API only); " : "",
                 "Ctrl-C stops the server");
    if (session.state()["mesh"].is_object())
      std::fprintf(stderr, "hquad: serve: mesh %s loaded\n", a.input.c_str());
  }
  if (a.open) open_browser(url);

  std::atomic<bool> signalled{false};
  std::thread waiter([&] {
    char byte = 0;
    while (::read(g_stop_pipe[0], &byte, 1) < 0 && errno == EINTR) {
    }
    if (byte == 1) signalled = true;
    http.stop();
  });
  const bool ok = http.listen_after_bind();
  if (!signalled) {  // the socket failed: wake the waiter
    const char byte = 2;
    [[maybe_unused]] const ssize_t n = ::write(g_stop_pipe[1], &byte, 1);
  }
  waiter.join();
  if (!a.quiet) std::fprintf(stderr, "hquad: serve: stopped\n");
  if (!ok && !signalled) throw hquad::IoError("the server stopped: its socket failed");
  return kOk;
}

}  // namespace

Subcommand add_serve(CLI::App& app) {
  auto args = std::make_shared<ServeArgs>();
  ServeArgs& a = *args;
  CLI::App* cmd = app.add_subcommand(
      "serve",
      "Serve the viewer: see the field, place constraints, remesh in the browser (JSON API in docs/SERVER.md)");
  cmd->add_option("input", a.input, "Mesh to open at start (optional; the page can upload one)");
  cmd->add_option("--port", a.port, "TCP port (0 = a free port); the URL is the first line on stdout")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--host", a.host, "Address to listen on (default only this machine)")->capture_default_str();
  cmd->add_flag("--open", a.open, "Open the URL with xdg-open");
  cmd->add_option("--max-upload-mb", a.max_upload_mb, "Largest mesh file the page may upload, in MiB")
      ->capture_default_str();
  cmd->add_option("--web-dir", a.web_dir,
                  "Folder of the page's files (default: web/ next to the executable, then ../share/hquad/web)");
  cmd->add_option("--weld", a.weld, "Merge vertices closer than this fraction of the bounding-box diagonal (0 = off)")
      ->capture_default_str();
  cmd->add_flag("--strict", a.strict, "Refuse non-manifold edges instead of cutting them into manifold sheets");
  cmd->add_flag("-q,--quiet", a.quiet, "No messages on stderr");
  return {cmd, [args] { return run_serve(*args); }};
}

}  // namespace hquad_cli
