// The server's state between requests.
#include "session.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <filesystem>
#include <fstream>
#include <random>

#include "hquad/api/report.h"
#include "hquad/errors.h"
#include "hquad/io/constraint_file.h"
#include "hquad/version.h"
#include "binary.h"
#include "remesh_json.h"

namespace hquad_cli::server {
namespace {

namespace fs = std::filesystem;
namespace api = hquad::api;

// A folder only this process uses: the system's temporary folder, the pid
// and 64 random bits, made with create_directory so an existing one (a
// guess, a link) is never taken over.
std::string make_temp_dir() {
  std::random_device rd;
  for (int tries = 0; tries < 16; ++tries) {
    char name[64];
    std::snprintf(name, sizeof name, "hquad-serve-%ld-%08x%08x", long(::getpid()), rd(), rd());
    const fs::path p = fs::temp_directory_path() / name;
    std::error_code ec;
    if (fs::create_directory(p, ec)) {
      fs::permissions(p, fs::perms::owner_all, fs::perm_options::replace, ec);
      return p.string();
    }
  }
  throw hquad::IoError("cannot create a temporary folder in " + fs::temp_directory_path().string());
}

Json vec3(const hquad::Vec3& p) { return Json::array({p.x(), p.y(), p.z()}); }

const char* kind_name(hquad::CriticalKind k) {
  switch (k) {
    case hquad::CriticalKind::Minimum: return "min";
    case hquad::CriticalKind::Maximum: return "max";
    case hquad::CriticalKind::Saddle: return "saddle";
    default: return "regular";
  }
}

// The stage that runs after `done` (what the progress bar names).
std::string next_stage(const std::string& done) {
  static const std::map<std::string, std::string> next = {
      {"constraints", "field"}, {"field", "gradient"}, {"gradient", "spacing"}, {"curvature", "spacing"}, {"features", "spacing"},
      {"spacing", "tracing"},   {"tracing", "extraction"}, {"extraction", "post-process"}};
  const auto it = next.find(done);
  return it == next.end() ? "finishing" : it->second;
}

}  // namespace

Session::Session(SessionOptions options) : options_(std::move(options)), temp_dir_(make_temp_dir()) {}

Session::~Session() {
  std::vector<std::pair<std::thread, std::shared_ptr<Job>>> threads;
  {
    std::lock_guard<std::mutex> lock(m_);
    for (auto& j : jobs_) j->cancel = true;
    threads = std::move(threads_);
  }
  for (auto& t : threads)
    if (t.first.joinable()) t.first.join();
  std::error_code ec;
  fs::remove_all(temp_dir_, ec);
}

Json Session::state() const {
  std::lock_guard<std::mutex> lock(m_);
  return {{"version", hquad::version()},
          {"mesh", mesh_ ? mesh_->info : Json(nullptr)},
          {"limits", {{"upload_bytes", options_.upload_bytes}}}};
}

std::shared_ptr<const MeshState> Session::load_mesh(std::string_view bytes, const std::string& name_given) {
  const std::string name = fs::path(name_given).filename().string();
  if (name.empty() || name == "." || name == "..")
    throw hquad::OptionError("name the file: POST /api/mesh?name=FILE.EXT (EXT: obj, off, ply, stl, gltf, glb)");
  auto s = std::make_shared<MeshState>();
  s->name = name;
  s->mesh = api::load_mesh_from_buffer(bytes, name, options_.load);
  const hquad::TriMesh& m = s->mesh.prepared.mesh;
  hquad::Vec3 lo = hquad::Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (hquad::Index v = 0; v < m.num_vertices(); ++v) {
    lo = lo.cwiseMin(m.position(v) + m.origin());
    hi = hi.cwiseMax(m.position(v) + m.origin());
  }
  s->geometry = encode_prepared_mesh(s->mesh);
  std::lock_guard<std::mutex> lock(m_);
  s->id = "m" + std::to_string(next_mesh_++);
  s->info = {{"id", s->id},
             {"name", name},
             {"info", api::mesh_report(s->mesh)},
             {"bbox", Json::array({vec3(lo), vec3(hi)})},
             {"diagonal", m.bbox_diagonal()}};
  // The upload is kept in the server's folder while it is the current mesh
  // (the only file the server writes).
  const std::string ext = fs::path(name).extension().string();
  if (mesh_) fs::remove(fs::path(temp_dir_) / ("mesh-" + mesh_->id + fs::path(mesh_->name).extension().string()));
  std::ofstream(fs::path(temp_dir_) / ("mesh-" + s->id + ext), std::ios::binary)
      .write(bytes.data(), std::streamsize(bytes.size()));
  mesh_ = s;
  fields_.clear();
  return s;
}

std::shared_ptr<const MeshState> Session::current_mesh() const {
  std::lock_guard<std::mutex> lock(m_);
  if (!mesh_) throw HttpError(409, "no mesh is loaded: POST /api/mesh?name=FILE.EXT with the file first");
  return mesh_;
}

std::shared_ptr<const MeshState> Session::mesh_for(const std::string& mesh_id) const {
  std::shared_ptr<const MeshState> m = current_mesh();
  if (mesh_id != m->id)
    throw HttpError(409, "mesh '" + mesh_id + "' is not the current mesh (" + m->id +
                             "): another mesh was loaded since; reload GET /api/state");
  return m;
}

api::ConstraintRequest Session::constraint_request(const Json& constraints) const {
  if (!constraints.is_object())
    throw hquad::ConstraintError("constraints: must be a JSON object (a constraint file as -c reads; {} = automatic)");
  api::ConstraintRequest r;
  api::parse_constraint_json(r, constraints.dump(), "constraints");
  return r;
}

Json Session::solve_field(const std::string& mesh_id, const Json& constraints, const std::string& weights) {
  const std::shared_ptr<const MeshState> ms = mesh_for(mesh_id);
  const api::ConstraintRequest request = constraint_request(constraints);
  api::FieldOptions fo;
  fo.weights = api::parse_weights(weights.empty() ? "cotan" : weights);
  // The field remesh traces: cotan falls back to mean-value weights where it
  // has spurious extrema, so the page shows what Remesh will use.
  fo.mean_value_fallback = true;
  std::unique_lock<std::mutex> solving(field_m_);
  api::StageClock clock;
  const api::ChosenConstraints chosen =
      api::choose_constraints(request, ms->mesh, api::field_cluster_radius(ms->mesh.prepared));
  const api::FieldResult fr = api::compute_field(ms->mesh, chosen, fo);
  solving.unlock();
  const double seconds = clock.lap();

  const hquad::PreparedMesh& pm = ms->mesh.prepared;
  Json critical = {{"minima", Json::array()}, {"maxima", Json::array()}, {"saddles", Json::array()}};
  Json points = Json::array();
  for (const hquad::CriticalSet& set : fr.critical.sets) {
    const bool min = set.kind == hquad::CriticalKind::Minimum ||
                     (set.kind == hquad::CriticalKind::Regular && set.lower_link_empty);
    const bool max = set.kind == hquad::CriticalKind::Maximum ||
                     (set.kind == hquad::CriticalKind::Regular && set.upper_link_empty);
    const bool saddle = set.kind == hquad::CriticalKind::Saddle;
    if (!min && !max && !saddle) continue;
    Json verts = Json::array();
    for (hquad::Index v : set.vertices) verts.push_back(pm.mesh_to_input[v]);
    critical[min ? "minima" : max ? "maxima" : "saddles"].push_back(verts);
    // The marker sits on the plateau's middle vertex (its only one, mostly).
    const hquad::Index v = set.vertices[set.vertices.size() / 2];
    const int multiplicity = saddle ? std::max(1, std::abs(set.index_doubled) / (set.on_boundary ? 1 : 2)) : 1;
    points.push_back({{"kind", min ? "min" : max ? "max" : kind_name(set.kind)},
                      {"position", vec3(pm.mesh.position(v) + pm.mesh.origin())},
                      {"input_vertex", pm.mesh_to_input[v]},
                      {"multiplicity", multiplicity}});
  }
  auto f = std::make_shared<FieldState>();
  f->mesh_id = ms->id;
  f->values = encode_values(fr.u);
  {
    std::lock_guard<std::mutex> lock(m_);
    f->id = "f" + std::to_string(next_field_++);
    if (mesh_ == ms) {  // a field of a mesh replaced meanwhile is not kept
      fields_.push_back(f);
      while (fields_.size() > options_.keep_fields) fields_.pop_front();
    }
  }
  return {{"mesh", ms->id},
          {"field", f->id},
          {"morse_ok", fr.critical.morse_ok},
          {"solve_seconds", fr.solve_seconds},
          {"seconds", seconds},
          {"weights", api::weights_name(fr.weights_used)},
          {"constraint_method", api::method_name(chosen.method)},
          {"critical", critical},
          {"points", points}};
}

std::shared_ptr<const FieldState> Session::field(const std::string& id) const {
  std::lock_guard<std::mutex> lock(m_);
  for (const auto& f : fields_)
    if (f->id == id) return f;
  throw HttpError(404, "no field '" + id + "' (fields of the current mesh are kept, the last " +
                           std::to_string(options_.keep_fields) + " of them)");
}

Json Session::auto_constraints(const std::string& mesh_id, const std::string& method) {
  const std::shared_ptr<const MeshState> ms = mesh_for(mesh_id);
  api::ConstraintRequest r;
  if (method == "auto" || method.empty()) r.auto_mode = true;
  else if (method == "diameter") r.diameter = true;
  else throw hquad::OptionError("method must be \"auto\" or \"diameter\", not '" + method + "'");
  std::lock_guard<std::mutex> solving(field_m_);
  const api::ChosenConstraints chosen =
      api::choose_constraints(r, ms->mesh, api::field_cluster_radius(ms->mesh.prepared));
  return Json::parse(hquad::constraints_to_json(api::constraints_as_spec(chosen, ms->mesh)));
}

std::string Session::start_remesh(const std::string& mesh_id, const Json& constraints, const Json& options) {
  const std::shared_ptr<const MeshState> ms = mesh_for(mesh_id);
  auto job = std::make_shared<Job>();
  job->mesh = ms;
  job->request = remesh_request_from_json(options);
  const api::ConstraintRequest spec = constraint_request(constraints);
  job->request.constraints.spec = spec.spec;
  job->request.constraints.spec_name = "constraints";
  job->request.options.keep_flow_lines = true;
  // Bad values are the request's fault: 400 now, not a failed job later.
  for (const api::PlannedRun& run : api::plan_memory_runs(job->request)) hquad::check_remesh_options(run.options);
  // Constraints given by vertex are resolved now, so a vertex out of range
  // is a 400 of this request, not a failed job.
  if (!job->request.constraints.spec.empty()) api::choose_constraints(job->request.constraints, ms->mesh, 1.0);
  std::lock_guard<std::mutex> lock(m_);
  job->id = "j" + std::to_string(next_job_++);
  for (auto& j : jobs_) j->cancel = true;  // superseded
  jobs_.push_back(job);
  while (jobs_.size() > options_.keep_jobs) jobs_.pop_front();
  // Threads of finished jobs are joined here, so they do not pile up.
  for (auto it = threads_.begin(); it != threads_.end();) {
    bool finished = false;
    {
      std::lock_guard<std::mutex> jl(it->second->m);
      finished = it->second->state == "done" || it->second->state == "failed" || it->second->state == "cancelled";
    }
    if (finished) {
      it->first.join();
      it = threads_.erase(it);
    } else {
      ++it;
    }
  }
  threads_.emplace_back(std::thread([this, job] { run_job(job); }), job);
  return job->id;
}

std::shared_ptr<Job> Session::job(const std::string& id) const {
  std::lock_guard<std::mutex> lock(m_);
  for (const auto& j : jobs_)
    if (j->id == id) return j;
  throw HttpError(404, "no remesh job '" + id + "' (the last " + std::to_string(options_.keep_jobs) +
                           " jobs are kept)");
}

void Session::run_job(const std::shared_ptr<Job>& job) {
  // One remesh at a time: a superseded job gives the cores up at its next
  // stage boundary, and this one starts then.
  std::lock_guard<std::mutex> running(run_m_);
  const auto set_state = [&job](const std::string& state) {
    std::lock_guard<std::mutex> lock(job->m);
    job->state = state;
  };
  if (job->cancel) return set_state("cancelled");
  {
    std::lock_guard<std::mutex> lock(job->m);
    job->state = "running";
    job->stage = "constraints";
  }
  api::Progress progress;
  int rounds = 0;
  progress.stage = [&job, &rounds](const std::string& name, double, const std::string&) {
    std::lock_guard<std::mutex> lock(job->m);
    if (std::find(job->stages_done.begin(), job->stages_done.end(), name) == job->stages_done.end())
      job->stages_done.push_back(name);
    job->stage = next_stage(name);
    // Rough: the field and gradient are a fifth of a typical run, the
    // tracing rounds most of the rest (each halving what is left).
    if (name == "field") job->fraction = 0.2;
    else if (name == "gradient") job->fraction = 0.3;
    else if (name == "extraction") job->fraction = 0.3 + 0.6 * (1 - std::pow(0.5, ++rounds));
    else if (name == "conforming" || name == "t-junctions" || name == "triangulate") job->fraction = 0.95;
  };
  progress.cancelled = [&job] { return job->cancel.load(); };
  try {
    const std::vector<api::PlannedRun> plan = api::plan_memory_runs(job->request);
    api::RemeshRunsResult result = api::compute_runs(job->mesh->mesh, job->request, plan, progress);
    Json report = api::remesh_report(job->mesh->mesh, job->request, result, 0);
    std::lock_guard<std::mutex> lock(job->m);
    job->result = std::move(result);
    job->report = std::move(report);
    job->state = "done";
    job->stage = "done";
    job->fraction = 1;
  } catch (const hquad::Cancelled&) {
    set_state("cancelled");
  } catch (const std::bad_alloc&) {
    std::lock_guard<std::mutex> lock(job->m);
    job->state = "failed";
    job->error = "out of memory";
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(job->m);
    job->state = "failed";
    job->error = e.what();
  }
}

Json Session::job_status(const Job& job) {
  std::lock_guard<std::mutex> lock(job.m);
  Json j = {{"job", job.id},
            {"mesh", job.mesh->id},
            {"state", job.state},
            {"stage", job.stage},
            {"stages_done", job.stages_done},
            {"fraction", job.fraction}};
  if (job.state == "failed") j["error"] = job.error;
  if (job.state == "done") j["report"] = job.report;
  return j;
}

}  // namespace hquad_cli::server
