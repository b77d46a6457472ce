// The remesh options `hquad remesh` and `hquad batch` both register.
#include "remesh_options.h"

namespace hquad_cli {

RemeshOptionSet add_remesh_options(CLI::App* cmd, RemeshOptionArgs& a) {
  RemeshOptionSet s;
  auto keep = [&s](CLI::Option* o) {
    s.all.push_back(o);
    return o;
  };
  keep(cmd->add_option("--weld", a.weld,
                       "Merge vertices closer than this fraction of the bounding-box diagonal (0 = off)"))
      ->capture_default_str();
  keep(cmd->add_flag("--strict", a.strict,
                     "Refuse non-manifold edges (exit 2) instead of cutting them into manifold sheets"));
  keep(cmd->add_option("-c,--constraints", a.constraints,
                       "Constraint file (JSON; see README). Without it: automatic constraints (--auto)"));
  s.spacing = keep(cmd->add_option(
      "--spacing", a.spacing,
      "Isotropic spacing h in model units; a list H1,H2,... writes one output per value ({} in OUT), "
      "every one or, if a value fails, none"));
  s.target_vertices = keep(
      cmd->add_option("--target-vertices", a.target_vertices,
                      "Choose h so the output has about N vertices (default 5000; every input part counts, and an N below "
                      "the fewest they can be written with is warned about, naming that floor); a list N1,N2,... as "
                      "for --spacing"));
  keep(cmd->add_option("--sizing", a.sizing,
                       "Sizing field: the wanted edge length per input vertex, from a PLY of the input with vertex "
                       "property h (as 'hquad field --sizing-out' writes) or a text file of one number per input "
                       "vertex in input order; replaces the constant h (alpha still applies); with "
                       "--target-vertices it is scaled to the count, keeping its ratios"));
  keep(cmd->add_option("--sizing-scale", a.sizing_scale, "Multiply the --sizing field by S"))->capture_default_str();
  keep(cmd->add_option("--max-deviation", a.max_deviation,
                       "Keep the output within D (a fraction of the bounding-box diagonal, e.g. 0.002) of the input and "
                       "the input within D of the output, refining the spacing only where it strays farther"));
  keep(cmd->add_option("--max-vertices", a.max_vertices,
                       "Vertex budget of --max-deviation (default 10 times the target): beyond it the run fails"));
  keep(cmd->add_option("--field", a.field,
                       "Use the field written by 'hquad field' for this mesh instead of solving it again"));
  keep(cmd->add_option("--alpha", a.alpha, "Curvature sensitivity of the spacing (paper eq. 13); 0 = isotropic"))
      ->capture_default_str();
  keep(cmd->add_option("--tau", a.tau, "Lines stop closer than tau*h to a line of their family"))
      ->capture_default_str();
  keep(cmd->add_option("--weights", a.weights, "Laplacian weights: cotan or mean-value"))->capture_default_str();
  keep(cmd->add_option("--feature-angle", a.feature_angle,
                       "Input edges with a dihedral angle above DEG degrees are sharp features, kept as output edges"))
      ->capture_default_str();
  keep(cmd->add_flag("--no-features", a.no_features, "Do not keep sharp features"));
  keep(cmd->add_flag("--conforming", a.conforming,
                     "Conforming output of quads and triangles only: T-junctions resolved, larger polygons cut"));
  keep(cmd->add_flag("--keep-t-junctions", a.keep_t_junctions,
                     "Keep every stopped flow line as it stops (the paper's output); by default stopped lines that "
                     "meet end to end across a few quads are carried on to each other"));
  keep(cmd->add_flag("--triangulate", a.triangulate,
                     "All-triangle output: each quad split along its shorter diagonal (after --conforming if given)"));
  keep(cmd->add_option("--symmetry", a.symmetry,
                       "Mirror-symmetric output about the plane x, y or z through the centre of the bounding box "
                       "(several: x,y): one part is remeshed, mirrored and welded along the plane"));
  keep(cmd->add_option("--symmetry-plane", a.symmetry_plane,
                       "Mirror-symmetric output about the plane nx*x + ny*y + nz*z = d, given as nx,ny,nz,d "
                       "(the side the normal points to is remeshed)"));
  keep(cmd->add_option("--symmetry-tolerance", a.symmetry_tolerance,
                       "Warn when the input's mirror image strays farther than this fraction of the bounding-box "
                       "diagonal from it"))
      ->capture_default_str();
  keep(cmd->add_flag("--quads-only", a.quads_only,
                     "All-quad output: the net traced at twice the spacing, made conforming, and every face split "
                     "into quads around its centre, new vertices on the surface (not with --triangulate)"));
  keep(cmd->add_option("--quads-method", a.quads_method,
                       "How --quads-only makes every face a quad: split (the net at twice the spacing, every face "
                       "split; fewer irregular vertices) or pair (the net finer, its triangles paired through strips "
                       "of quads; fewer folded faces and mostly a lower Hausdorff distance, more irregular vertices); "
                       "default split")
           ->check(CLI::IsMember({"split", "pair"})));
  const std::size_t before = cmd->get_options().size();
  add_auto(cmd, a.autoc);
  const std::vector<CLI::Option*> opts = cmd->get_options();
  for (std::size_t i = before; i < opts.size(); ++i) s.all.push_back(opts[i]);
  return s;
}

hquad::SymmetryOptions symmetry_options(const RemeshOptionArgs& a) {
  hquad::SymmetryOptions s;
  s.axes = a.symmetry;
  s.tolerance = a.symmetry_tolerance;
  if (!a.symmetry_plane.empty()) hquad::parse_symmetry_plane(a.symmetry_plane, s);
  hquad::check_symmetry_options(s);
  return s;
}

std::vector<std::pair<std::string, std::string>> given_options(const RemeshOptionSet& set) {
  std::vector<std::pair<std::string, std::string>> given;
  for (const CLI::Option* o : set.all) {
    if (o->count() == 0) continue;
    // The long name ("--alpha"); every option here has one.
    const std::string name = "--" + o->get_lnames().front();
    if (o->get_expected_max() == 0) {  // a flag
      given.push_back({name, ""});
      continue;
    }
    for (const std::string& v : o->results()) given.push_back({name, v});
  }
  return given;
}

hquad::batch::OptionNames option_names(const RemeshOptionSet& set) {
  hquad::batch::OptionNames names;
  for (const CLI::Option* o : set.all) {
    names.options.push_back(o->get_lnames().front());
    if (o->get_expected_max() == 0) names.flags.push_back(o->get_lnames().front());
  }
  return names;
}

hquad::api::RemeshRequest remesh_request_of(const RemeshOptionArgs& a, bool spacing_given, bool target_given) {
  namespace api = hquad::api;
  if (spacing_given && target_given) throw hquad::OptionError("give --spacing or --target-vertices, not both");
  api::RemeshRequest request;
  hquad::RemeshOptions& o = request.options;
  o.weights = api::parse_weights(a.weights);
  o.alpha = a.alpha;
  o.tau = a.tau;
  o.features = !a.no_features;
  o.feature_angle_deg = a.feature_angle;
  o.conforming = a.conforming;
  o.triangulate = a.triangulate;
  o.quads_only = a.quads_only;
  o.quads_method = api::parse_quads_method(a.quads_method, a.quads_only);
  o.join_t_junctions = !a.keep_t_junctions;
  request.vary = spacing_given ? api::RunParameter::Spacing : api::RunParameter::TargetVertices;
  request.values = spacing_given ? parse_number_list(a.spacing, "--spacing")
                                 : parse_number_list(a.target_vertices, "--target-vertices");
  request.field_file = a.field;
  o.max_deviation = a.max_deviation;
  o.max_vertices = a.max_vertices;
  request.sizing_file = a.sizing;
  request.sizing_scale = a.sizing_scale;
  if (!a.sizing.empty() && !target_given) {
    // The field as given: no count to steer towards.
    request.values.clear();
    o.target_vertices = 0;
  }
  request.weld = a.weld;
  request.symmetry = symmetry_options(a);
  request.constraints = constraint_request(a.autoc, "");
  request.constraints.spec_name = a.constraints;
  return request;
}

}  // namespace hquad_cli
