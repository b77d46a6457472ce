// Bundles the page into one folder the server serves: index.html, app.js
// (src/main.js and three.js, minified, with a source map) and app.css.
// Usage: node build.mjs [OUTDIR] (default ../build/web).
import { build } from 'esbuild';
import { copyFile, mkdir } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const outdir = path.resolve(process.argv[2] ?? path.join(here, '..', 'build', 'web'));
await mkdir(outdir, { recursive: true });
await build({
  entryPoints: [path.join(here, 'src', 'main.js')],
  bundle: true,
  format: 'esm',
  target: ['es2020'],
  minify: true,
  sourcemap: true,
  // The bundle is the same bytes for the same sources (no dates or paths of
  // this machine in it), so a rebuild changes nothing it need not.
  legalComments: 'none',
  outfile: path.join(outdir, 'app.js'),
  logLevel: 'warning',
});
await build({
  entryPoints: [path.join(here, 'app.css')],
  bundle: true,
  minify: true,
  outfile: path.join(outdir, 'app.css'),
  logLevel: 'warning',
});
await copyFile(path.join(here, 'index.html'), path.join(outdir, 'index.html'));
