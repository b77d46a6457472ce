// The API's routes.
#include "routes.h"

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "hquad/errors.h"
#include "hquad/io/read_mesh.h"
#include "hquad/io/write_mesh.h"
#include "binary.h"
#include "static_files.h"

#include <httplib.h>  // last: see routes.h

namespace hquad_cli::server {
namespace {

namespace api = hquad::api;

void send_error(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(Json({{"error", message}}).dump(), "application/json");
}

void send_json(httplib::Response& res, const Json& j, int status = 200) {
  res.status = status;
  res.set_content(j.dump(), "application/json");
}

// Runs a handler, mapping what it throws to a status: the request's fault
// (malformed JSON, a bad option or constraint, a bad mesh file) is 400, a
// stale or unknown id its HttpError status, a library failure 500.
void guarded(httplib::Response& res, const std::function<void()>& f) {
  try {
    f();
  } catch (const HttpError& e) {
    send_error(res, e.status, e.what());
  } catch (const hquad::OptionError& e) {
    send_error(res, 400, e.what());
  } catch (const hquad::ConstraintError& e) {
    send_error(res, 400, e.what());
  } catch (const hquad::InputError& e) {
    send_error(res, 400, e.what());
  } catch (const hquad::TopologyError& e) {
    send_error(res, 400, e.what());
  } catch (const hquad::IoError& e) {
    send_error(res, 400, e.what());
  } catch (const std::bad_alloc&) {
    send_error(res, 500, "out of memory");
  } catch (const std::exception& e) {
    send_error(res, 500, e.what());
  }
}

// The deepest nesting of [ and { outside strings: nlohmann's parser and
// the destructor of what it builds recurse, so a body of a million '['
// must be refused before it is parsed.
int nesting_depth(const std::string& s) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : s) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') deepest = std::max(deepest, ++depth);
    else if (c == ']' || c == '}') --depth;
  }
  return deepest;
}

// The request's JSON object, checked: size, depth, syntax, and only the
// keys `allowed` (an unknown key is a 400 naming it).
Json json_body(const httplib::Request& req, const RouteOptions& o, const std::set<std::string>& allowed) {
  if (req.body.size() > o.json_bytes)
    throw HttpError(413, "the JSON body has " + std::to_string(req.body.size()) + " bytes; at most " +
                             std::to_string(o.json_bytes) + " are accepted");
  if (nesting_depth(req.body) > o.json_depth)
    throw HttpError(400, "the JSON body is nested deeper than " + std::to_string(o.json_depth) + " levels");
  Json j;
  try {
    j = Json::parse(req.body);
  } catch (const Json::parse_error& e) {
    throw HttpError(400, std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object()) throw HttpError(400, "the body must be a JSON object");
  for (const auto& [key, value] : j.items())
    if (!allowed.count(key)) {
      std::string keys;
      for (const std::string& k : allowed) keys += (keys.empty() ? "" : ", ") + k;
      throw HttpError(400, "unknown key '" + key + "' (keys: " + keys + ")");
    }
  return j;
}

std::string string_key(const Json& j, const std::string& key, bool required, const std::string& fallback = "") {
  if (!j.contains(key)) {
    if (required) throw HttpError(400, "the body needs \"" + key + "\"");
    return fallback;
  }
  if (!j[key].is_string()) throw HttpError(400, "\"" + key + "\" must be a string");
  return j[key].get<std::string>();
}

Json object_key(const Json& j, const std::string& key) {
  if (!j.contains(key)) return Json::object();
  if (!j[key].is_object()) throw HttpError(400, "\"" + key + "\" must be a JSON object");
  return j[key];
}

std::shared_ptr<Job> done_job(Session& s, const std::string& id) {
  std::shared_ptr<Job> job = s.job(id);
  std::lock_guard<std::mutex> lock(job->m);
  if (job->state != "done")
    throw HttpError(409, "job '" + id + "' is " + job->state + ": its results are there when it is done");
  return job;
}

void send_binary(httplib::Response& res, std::string bytes) {
  res.status = 200;
  res.set_content(std::move(bytes), "application/octet-stream");
}

// The API paths, for telling a wrong method (405) from an unknown path (404).
bool is_api_path(const std::string& p) {
  static const std::regex known(
      R"(/api/(state|mesh|mesh/geometry|field|field/[^/]+|constraints/auto|remesh|remesh/[^/]+(/(mesh|lines|download|report))?))");
  return std::regex_match(p, known);
}

}  // namespace

void add_routes(httplib::Server& server, Session& session, const RouteOptions& o) {
  Session& s = session;
  server.Get("/api/state", [&s](const httplib::Request&, httplib::Response& res) {
    guarded(res, [&] { send_json(res, s.state()); });
  });
  server.Post("/api/mesh", [&s](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] { send_json(res, s.load_mesh(req.body, req.get_param_value("name"))->info); });
  });
  server.Get("/api/mesh/geometry", [&s](const httplib::Request&, httplib::Response& res) {
    guarded(res, [&] {
      const auto m = s.current_mesh();
      res.set_header("X-Hquad-Mesh", m->id);
      send_binary(res, m->geometry);
    });
  });
  server.Post("/api/field", [&s, o](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      const Json j = json_body(req, o, {"mesh", "constraints", "weights"});
      send_json(res, s.solve_field(string_key(j, "mesh", true), object_key(j, "constraints"),
                                   string_key(j, "weights", false, "cotan")));
    });
  });
  server.Get(R"(/api/field/([^/]+))", [&s](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      const auto f = s.field(req.matches[1]);
      res.set_header("X-Hquad-Mesh", f->mesh_id);
      send_binary(res, f->values);
    });
  });
  server.Post("/api/constraints/auto", [&s, o](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      const Json j = json_body(req, o, {"mesh", "method"});
      send_json(res, s.auto_constraints(string_key(j, "mesh", true), string_key(j, "method", false, "auto")));
    });
  });
  server.Post("/api/remesh", [&s, o](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      const Json j = json_body(req, o, {"mesh", "constraints", "options"});
      const std::string id =
          s.start_remesh(string_key(j, "mesh", true), object_key(j, "constraints"), object_key(j, "options"));
      send_json(res, {{"job", id}}, 202);
    });
  });
  server.Get(R"(/api/remesh/([^/]+))", [&s](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] { send_json(res, Session::job_status(*s.job(req.matches[1]))); });
  });
  server.Get(R"(/api/remesh/([^/]+)/mesh)", [&s](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] { send_binary(res, encode_poly_mesh(done_job(s, req.matches[1])->result.runs[0].result.mesh)); });
  });
  server.Get(R"(/api/remesh/([^/]+)/lines)", [&s](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] { send_binary(res, encode_lines(done_job(s, req.matches[1])->result.runs[0].result.flow_lines)); });
  });
  server.Get(R"(/api/remesh/([^/]+)/download)", [&s](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      const std::string format = req.has_param("format") ? req.get_param_value("format") : "obj";
      static const std::set<std::string> formats = {"obj", "ply", "off", "gltf", "glb"};
      if (!formats.count(format))
        throw HttpError(400, "format must be obj, ply, off, gltf or glb, not '" + format + "'");
      const auto job = done_job(s, req.matches[1]);
      const std::string name = "remeshed." + format;
      std::string bytes = hquad::write_mesh_to_string(job->result.runs[0].result.mesh, hquad::format_from_path(name));
      res.set_header("Content-Disposition", "attachment; filename=\"" + name + "\"");
      res.set_content(std::move(bytes), format == "gltf" ? "model/gltf+json"
                                        : format == "glb" ? "model/gltf-binary"
                                                          : "application/octet-stream");
    });
  });
  server.Get(R"(/api/remesh/([^/]+)/report)", [&s](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      const auto job = done_job(s, req.matches[1]);
      res.set_header("Content-Disposition", "attachment; filename=\"report.json\"");
      res.set_content(job->report.dump(2) + "\n", "application/json");
    });
  });

  // Anything else under /api: a known path with another method is 405.
  const auto api_fallback = [](const httplib::Request& req, httplib::Response& res) {
    if (is_api_path(req.path)) send_error(res, 405, req.method + " is not allowed on " + req.path);
    else send_error(res, 404, "no such API path: " + req.path + " (see docs/SERVER.md)");
  };
  server.Get(R"(/api/.*)", api_fallback);
  server.Post(R"(/api/.*)", api_fallback);
  server.Put(R"(/api/.*)", api_fallback);
  server.Delete(R"(/api/.*)", api_fallback);
  server.Patch(R"(/api/.*)", api_fallback);

  // The page's files.
  const std::string web = o.web_dir;
  server.Get(R"(/.*)", [web](const httplib::Request& req, httplib::Response& res) {
    if (web.empty()) {
      const bool page = req.path == "/" || req.path == "/index.html";
      return send_error(res, 404,
                        page ? "the viewer's page was not built: build hquad with npm installed (HQUAD_BUILD_WEB) or "
                               "give --web-dir DIR; the API under /api still works"
                             : "no such file: " + req.path);
    }
    const StaticFile f = resolve_static(web, req.path);
    if (f.status != 200) return send_error(res, f.status, f.error);
    std::ifstream in(f.path, std::ios::binary);
    std::ostringstream content;
    content << in.rdbuf();
    res.set_content(content.str(), f.mime);
  });
  const auto read_only = [](const httplib::Request& req, httplib::Response& res) {
    send_error(res, 405, req.method + " is not allowed on " + req.path + " (the page's files are read-only)");
  };
  server.Post(R"(/.*)", read_only);
  server.Put(R"(/.*)", read_only);
  server.Delete(R"(/.*)", read_only);
  server.Patch(R"(/.*)", read_only);

  // What httplib refuses by itself (a body over the limit: 413, a request
  // it cannot parse: 400) gets a JSON reason too.
  const std::size_t limit = s.options().upload_bytes;
  server.set_error_handler([limit](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    const std::string why = res.status == 413   ? "the upload is larger than the limit of " + std::to_string(limit) +
                                                      " bytes (hquad serve --max-upload-mb)"
                            : res.status == 400 ? "malformed HTTP request"
                            : res.status == 404 ? "no such path"
                                                : "request refused";
    send_error(res, res.status, why);
  });
  server.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string why = "internal error";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      why = e.what();
    } catch (...) {
    }
    send_error(res, 500, why);
  });
}

}  // namespace hquad_cli::server
