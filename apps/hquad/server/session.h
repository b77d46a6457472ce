#pragma once
// What `hquad serve` holds between requests: the current mesh, the fields
// solved on it, the remesh jobs and their worker threads, and the server's
// own temporary folder. Thread-safe: the HTTP server calls it from its pool.
// Everything it computes goes through the API of src/hquad/api.
#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "hquad/api/constraints.h"
#include "hquad/api/field.h"
#include "hquad/api/load.h"
#include "hquad/api/remesh_runs.h"

namespace hquad_cli::server {

using Json = nlohmann::json;

/// A request the server refuses with this HTTP status (404 unknown job or
/// field, 409 stale mesh id or a job not done yet).
struct HttpError : std::runtime_error {
  HttpError(int code, const std::string& message) : std::runtime_error(message), status(code) {}
  int status;
};

struct SessionOptions {
  hquad::api::LoadOptions load;   ///< --weld, --strict
  std::size_t upload_bytes = 256u << 20;  ///< --max-upload-mb
  /// Fields and jobs kept (older ones answer 404): bounded memory.
  std::size_t keep_fields = 16, keep_jobs = 8;
};

/// The loaded mesh and what GET /api/state shows of it.
struct MeshState {
  std::string id;    ///< "m3"
  std::string name;  ///< the file name given
  hquad::api::LoadedMesh mesh;
  Json info;         ///< MESHINFO (docs/SERVER.md)
  std::string geometry;  ///< the binary of GET /api/mesh/geometry, made once
};

struct FieldState {
  std::string id, mesh_id;
  std::string values;  ///< float32 per prepared vertex (GET /api/field/ID)
};

/// One remesh run in its worker thread.
struct Job {
  std::string id;
  std::shared_ptr<const MeshState> mesh;
  hquad::api::RemeshRequest request;
  std::atomic<bool> cancel{false};

  mutable std::mutex m;  // guards everything below
  std::string state = "queued";  ///< queued, running, done, failed, cancelled
  std::string stage;             ///< the stage running now
  std::vector<std::string> stages_done;
  double fraction = 0;
  std::string error;
  Json report;
  hquad::api::RemeshRunsResult result;  ///< when done
};

class Session {
 public:
  explicit Session(SessionOptions options);
  /// Cancels running jobs, joins their threads and removes the temporary folder.
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  const SessionOptions& options() const { return options_; }
  /// The server's temporary folder (created by the constructor).
  const std::string& temp_dir() const { return temp_dir_; }

  /// GET /api/state.
  Json state() const;

  /// Reads and prepares a mesh file's bytes (`name` gives the format) and
  /// makes it the current mesh. Throws the reader's typed errors.
  std::shared_ptr<const MeshState> load_mesh(std::string_view bytes, const std::string& name);
  /// The current mesh; HttpError 409 when none is loaded.
  std::shared_ptr<const MeshState> current_mesh() const;
  /// The current mesh if its id is `mesh_id`; HttpError 409 otherwise.
  std::shared_ptr<const MeshState> mesh_for(const std::string& mesh_id) const;

  /// POST /api/field: the field under `constraints` (a constraint file
  /// object; {} = automatic) and its critical sets.
  Json solve_field(const std::string& mesh_id, const Json& constraints, const std::string& weights);
  /// The values of field `id`; HttpError 404 when unknown (or dropped).
  std::shared_ptr<const FieldState> field(const std::string& id) const;

  /// POST /api/constraints/auto: the automatic or diameter constraints as
  /// a constraint file object.
  Json auto_constraints(const std::string& mesh_id, const std::string& method);

  /// POST /api/remesh: starts a job (cancelling the one running) and
  /// returns its id. Throws OptionError / ConstraintError for bad requests
  /// before any thread starts.
  std::string start_remesh(const std::string& mesh_id, const Json& constraints, const Json& options);
  /// The job; HttpError 404 when unknown.
  std::shared_ptr<Job> job(const std::string& id) const;
  /// GET /api/remesh/ID.
  static Json job_status(const Job& job);

 private:
  void run_job(const std::shared_ptr<Job>& job);
  hquad::api::ConstraintRequest constraint_request(const Json& constraints) const;

  SessionOptions options_;
  std::string temp_dir_;
  mutable std::mutex m_;  // guards the members below
  std::shared_ptr<const MeshState> mesh_;
  std::size_t next_mesh_ = 1, next_field_ = 1, next_job_ = 1;
  std::deque<std::shared_ptr<const FieldState>> fields_;
  std::deque<std::shared_ptr<Job>> jobs_;
  std::vector<std::pair<std::thread, std::shared_ptr<Job>>> threads_;
  std::mutex run_m_;    // held by the one job computing: one remesh at a time
  std::mutex field_m_;  // one field solve at a time (they share the cores)
};

}  // namespace hquad_cli::server
