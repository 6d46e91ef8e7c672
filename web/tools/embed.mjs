// Writes a C++ source defining kinsweep::cli::web_assets() (cli/serve_assets.hpp) with the
// bytes of the built page, so `kinsweep serve` needs no files beside it.
// Usage: node embed.mjs OUT.cpp /url/path=FILE ...
import { readFileSync, writeFileSync } from 'node:fs';
import { extname } from 'node:path';

const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
};

const [out, ...specs] = process.argv.slice(2);
if (!out || specs.length === 0) {
  console.error('usage: node embed.mjs OUT.cpp /url/path=FILE ...');
  process.exit(2);
}
let arrays = '';
let table = '';
specs.forEach((spec, i) => {
  const eq = spec.indexOf('=');
  const url = spec.slice(0, eq);
  const file = spec.slice(eq + 1);
  const mime = MIME[extname(file)];
  if (eq <= 0 || !mime) {
    console.error(`embed.mjs: '${spec}': expected /url/path=FILE with a known extension`);
    process.exit(2);
  }
  const bytes = readFileSync(file);
  const lines = [];
  for (let k = 0; k < bytes.length; k += 32) lines.push(Array.from(bytes.subarray(k, k + 32)).join(','));
  arrays += `const unsigned char asset_${i}[] = {\n${lines.join(',\n')}${bytes.length ? ',' : ''}0};\n`;
  table += `    {${JSON.stringify(url)}, ${JSON.stringify(mime)}, asset_${i}, ${bytes.length}},\n`;
});
const source = `// Built from web/ by web/tools/embed.mjs; do not edit.
#include "serve_assets.hpp"

namespace kinsweep::cli {
namespace {
${arrays}
const WebAsset assets[] = {
${table}};
}  // namespace

std::span<const WebAsset> web_assets() { return assets; }

}  // namespace kinsweep::cli
`;
writeFileSync(out, source);
