// The result's statistics: from the report (what `hquad remesh --report`
// writes) and from the mesh itself (faces by size, irregular vertices).
const $ = (id) => document.getElementById(id);

const PIPELINE_ORDER = ['read', 'prepare', 'symmetry', 'constraints', 'field', 'gradient', 'curvature', 'spacing',
  'features', 'tracing', 'extraction', 't-junctions', 'conforming', 'triangulate', 'write'];

function fmt(x, digits = 3) {
  if (typeof x !== 'number') return String(x ?? '–');
  return Number.isInteger(x) ? x.toLocaleString('en-US') : x.toPrecision(digits);
}

/** report: the job's report JSON; meshStats: ResultView.meshStats(); target: asked vertex count or null. */
export function renderStats(report, meshStats, target) {
  const rows = [];
  const row = (name, value, id) => rows.push([name, value, id]);
  const head = (name) => rows.push([name, null, null, true]);
  const vertices = report.vertices ?? meshStats?.vertices;
  const off = target ? ` (${vertices >= target ? '+' : '−'}${Math.abs(((vertices - target) / target) * 100).toFixed(1)}%)` : '';
  row('Vertices', `${fmt(vertices)}${off}`, 'stat-vertices');
  if (target) row('Target', fmt(target), 'stat-target');
  row('Faces', fmt(report.faces ?? meshStats?.faces), 'stat-faces');
  const bySize = report.faces_by_size ?? meshStats?.bySize ?? {};
  const total = Object.values(bySize).reduce((a, b) => a + b, 0);
  const quads = bySize[4] ?? 0;
  row('Quad fraction', total ? `${((quads / total) * 100).toFixed(1)}%` : '–', 'stat-quad-fraction');
  head('Faces by size');
  for (const [size, count] of Object.entries(bySize).sort((a, b) => a[0] - b[0])) {
    const name = { 3: 'triangles', 4: 'quads', 5: 'pentagons', 6: 'hexagons' }[size] ?? `${size}-gons`;
    row(`  ${name}`, fmt(count));
  }
  head('Layout');
  if (meshStats) row('Irregular vertices', fmt(meshStats.irregular), 'stat-irregular');
  row('Critical points (min/max/saddle)', `${fmt(report.minima)} / ${fmt(report.maxima)} / ${fmt(report.saddles)}`);
  if ('t_junctions' in report) row('T-junctions', fmt(report.t_junctions));
  row('Gradient lines / isolines', `${fmt(report.gradient_lines)} / ${fmt(report.isolines)}`);
  row('Spacing', fmt(report.spacing));
  row('Attempts', fmt(report.attempts));
  row('Closed / manifold', `${report.closed ? 'yes' : 'no'} / ${report.manifold ? 'yes' : 'no'}`);
  row('Euler characteristic', fmt(report.euler_characteristic));
  if (report.stages) {
    const total = Object.values(report.stages).reduce((a, b) => a + b, 0);
    head(`Stage times (${total.toFixed(2)} s)`);
    // In the pipeline's order (the report's object is sorted by name).
    const rank = (stage) => {
      const i = PIPELINE_ORDER.indexOf(stage);
      return i < 0 ? PIPELINE_ORDER.length : i;
    };
    const stages = Object.entries(report.stages).sort((a, b) => rank(a[0]) - rank(b[0]));
    for (const [stage, seconds] of stages) row(`  ${stage}`, `${seconds.toFixed(3)} s`);
  }
  const table = $('stats');
  table.replaceChildren();
  for (const [name, value, id, isHead] of rows) {
    const tr = document.createElement('tr');
    if (isHead) tr.className = 'head';
    const a = document.createElement('td');
    a.textContent = name;
    tr.appendChild(a);
    const b = document.createElement('td');
    if (id) b.id = id;
    if (value !== null) b.textContent = value;
    tr.appendChild(b);
    table.appendChild(tr);
  }
  $('stats').dataset.vertices = String(vertices);
}
