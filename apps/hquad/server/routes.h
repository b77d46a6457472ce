#pragma once
// The HTTP side of `hquad serve`: the API's routes (docs/SERVER.md) and the
// page's files on an httplib::Server, every error a JSON {"error": ...}.
#include <string>

#include "session.h"

// httplib.h comes after every hquad header in each .cpp: it pulls in
// <resolv.h>, whose `_res` macro breaks Eigen's headers.
namespace httplib {
class Server;
}

namespace hquad_cli::server {

struct RouteOptions {
  std::string web_dir;  ///< the page's folder; empty = none built (GET / answers 404 saying so)
  /// Largest JSON body accepted (bytes): constraint files of many curves fit
  /// easily; more is a 413. Default 16 MiB.
  std::size_t json_bytes = 16u << 20;
  /// Deepest nesting of arrays and objects in a JSON body. Default 32.
  int json_depth = 32;
};

/// Registers every route of the API and the static files on `server`,
/// answering from `session` (which must outlive the server).
void add_routes(httplib::Server& server, Session& session, const RouteOptions& options);

}  // namespace hquad_cli::server
