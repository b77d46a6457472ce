#pragma once
// Everything a front end (the CLI, the viewer's server, the Python module)
// needs: the API layer in hquad/api/ and the types it returns. Front ends
// include this and nothing below it.
//
//   load_mesh          path or arrays -> prepared mesh + repair report   (api/load.h)
//   choose_constraints spec / auto / diameter -> vertex constraints      (api/constraints.h)
//   read_field_for     a field file, checked against the mesh            (api/constraints.h)
//   compute_field      solve, gradient, critical points, Morse check     (api/field.h)
//   plan_runs,         one or several remesh runs from one field,
//   remesh_runs          all outputs written or none                     (api/remesh_runs.h)
//   *_report           results -> the JSON of --report and --json        (api/report.h)
//   Progress           stage and note callbacks; the library never prints (api/progress.h)
//   collect_jobs, job_hash, results records, run_process_pool
//                      batch runs: job lists, resume hashes, results.jsonl,
//                      worker processes                                  (batch/)
#include "hquad/api/constraints.h"
#include "hquad/api/field.h"
#include "hquad/api/load.h"
#include "hquad/api/outputs.h"
#include "hquad/api/progress.h"
#include "hquad/api/remesh_runs.h"
#include "hquad/api/report.h"
#include "hquad/batch/job_hash.h"
#include "hquad/batch/job_list.h"
#include "hquad/batch/process_pool.h"
#include "hquad/batch/results_file.h"
#include "hquad/batch/worker_plan.h"
#include "hquad/errors.h"
#include "hquad/io/constraint_file.h"
#include "hquad/io/read_mesh.h"
#include "hquad/io/staged_output.h"
#include "hquad/io/write_mesh.h"
#include "hquad/remesh.h"
#include "hquad/version.h"
