// Bundles the viewer (its glue, three.js and uPlot) into one script and one style sheet, which
// irk embeds in every view.html: node build.mjs OUTPUT_DIR
import * as esbuild from 'esbuild';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const out = process.argv[2];
if (!out) {
  console.error('usage: node build.mjs OUTPUT_DIR');
  process.exit(2);
}
await esbuild.build({
  entryPoints: [path.join(here, 'src', 'main.js')],
  bundle: true,
  minify: true,
  format: 'iife',
  target: ['es2020'],
  outfile: path.join(out, 'viewer.js'),
  legalComments: 'eof',
  logLevel: 'warning',
});
