// Builds the distributable viewer from web/: one classic script (our ES
// modules with three.js and uPlot bundled in, so that it also runs inlined in
// a standalone page opened from file://, where module imports are blocked),
// one style sheet, the two pages, and the standalone page template; and the
// campaign report (docs/campaign-format.md#report): its page and its script,
// with uPlot but not three.js, which it does not draw with.
//
//   node web/build.mjs --out DIR     writes the files into DIR (web/dist for a quick look)
//   node web/build.mjs --cpp FILE    writes them as a C++ source for the cotransport binary
//
// Needs `npm ci --prefix web` first; reads nothing outside web/.

import { readFileSync, mkdirSync, writeFileSync, renameSync, existsSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const WEB = dirname(fileURLToPath(import.meta.url));
const STYLE_LINK = '<link rel="stylesheet" href="style.css">';
const SCRIPT_TAG = '<script src="viewer.js"></script>';
// cotransport_site replaces this marker comment with the run's data in a standalone page.
const RUN_MARKER = '<!--cotransport:run-->';

function fail(message) {
  console.error(`web/build.mjs: ${message}`);
  process.exit(1);
}

function parseArguments(argv) {
  const options = {};
  for (let i = 0; i < argv.length; i += 2) {
    const [flag, value] = [argv[i], argv[i + 1]];
    if ((flag !== '--out' && flag !== '--cpp') || value === undefined) {
      fail(`usage: node build.mjs [--out DIR] [--cpp FILE] (got ${JSON.stringify(argv.join(' '))})`);
    }
    options[flag.slice(2)] = resolve(value);
  }
  if (!options.out && !options.cpp) fail('nothing to do: give --out DIR and/or --cpp FILE');
  return options;
}

async function bundleScript(entryPoint) {
  if (!existsSync(join(WEB, 'node_modules', 'esbuild')) || !existsSync(join(WEB, 'node_modules', 'three'))) {
    fail(`${join(WEB, 'node_modules')} lacks esbuild or three: run \`npm ci --prefix web\` first`);
  }
  const esbuild = await import('esbuild');
  const result = await esbuild.build({
    absWorkingDir: WEB,
    entryPoints: [entryPoint],
    bundle: true,
    format: 'iife',
    minify: true,
    target: 'es2020',
    legalComments: 'eof',
    write: false,
    logLevel: 'warning',
  });
  return result.outputFiles[0].text;
}

function read(relative) {
  return readFileSync(join(WEB, relative), 'utf8');
}

// Text inlined into <script> or <style> must not close the element early.
function checkInlinable(name, text) {
  for (const bad of ['</script', '</style', '<!--']) {
    if (text.toLowerCase().includes(bad)) fail(`${name} contains "${bad}", so it cannot be inlined in a page`);
  }
}

function replaceOnce(text, what, replacement, name) {
  const at = text.indexOf(what);
  if (at < 0 || text.indexOf(what, at + 1) >= 0) fail(`${name} must contain ${JSON.stringify(what)} exactly once`);
  return text.slice(0, at) + replacement + text.slice(at + what.length);
}

async function buildFiles() {
  const script = await bundleScript('src/main.js');
  const reportScript = await bundleScript('src/report_main.js');
  const style = read('node_modules/uplot/dist/uPlot.min.css') + '\n' + read('style.css');
  const viewerPage = read('viewer.html');
  checkInlinable('the bundled viewer script', script);
  checkInlinable('style.css', style);
  let standalone = replaceOnce(viewerPage, STYLE_LINK, `<style>\n${style}</style>`, 'viewer.html');
  standalone = replaceOnce(standalone, SCRIPT_TAG, `${RUN_MARKER}\n<script>\n${script}</script>`, 'viewer.html');
  return {
    'index.html': read('index.html'),
    'viewer.html': viewerPage,
    'viewer.js': script,
    'style.css': style,
    'standalone.html': standalone,
    'report.html': read('report.html'),
    'report.js': reportScript,
  };
}

// Writes beside the target, then renames, so a build never leaves half a file.
function writeAtomically(path, content) {
  mkdirSync(dirname(path), { recursive: true });
  const temporary = `${path}.partial-${process.pid}`;
  writeFileSync(temporary, content);
  renameSync(temporary, path);
}

// A C++ string literal of `text`'s UTF-8 bytes, in lines of at most ~100 columns.
function cppStringLiteral(text) {
  const bytes = Buffer.from(text, 'utf8');
  const lines = [];
  let line = '';
  for (const byte of bytes) {
    let piece;
    if (byte === 0x5c) piece = '\\\\';
    else if (byte === 0x22) piece = '\\"';
    else if (byte === 0x3f) piece = '\\?';  // never a trigraph
    else if (byte >= 0x20 && byte < 0x7f) piece = String.fromCharCode(byte);
    else piece = '\\' + byte.toString(8).padStart(3, '0');  // octal: at most 3 digits, never swallows the next
    line += piece;
    if (line.length >= 100 || byte === 0x0a) {
      lines.push(`"${line}"`);
      line = '';
    }
  }
  if (line.length > 0 || lines.length === 0) lines.push(`"${line}"`);
  return lines.join('\n');
}

function cppSource(files) {
  const names = Object.keys(files);
  const arrays = names.map((name, i) => `// ${name}\nconst char kFile${i}[] =\n${cppStringLiteral(files[name])};\n`);
  const entries = names.map((name, i) => `      {"${name}", std::string_view(kFile${i}, sizeof(kFile${i}) - 1)},`);
  return `// Generated by web/build.mjs from the files in web/; do not edit.
#include "app/site/embedded_viewer.h"

namespace cot {
namespace {

${arrays.join('\n')}
}  // namespace

const std::vector<EmbeddedFile>& embedded_viewer_files() {
  static const std::vector<EmbeddedFile> files = {
${entries.join('\n')}
  };
  return files;
}

}  // namespace cot
`;
}

const options = parseArguments(process.argv.slice(2));
const files = await buildFiles();
if (options.out) for (const [name, content] of Object.entries(files)) writeAtomically(join(options.out, name), content);
if (options.cpp) writeAtomically(options.cpp, cppSource(files));
