// The browser check of scripts/check-docs.sh: loads each page headless in Debian's
// Chromium (Playwright's playwright-core, no browser download) from the file system and
// fails, naming the page and the reason, unless
//   - the console shows no error and the page throws none;
//   - it requests nothing outside its own directory (data: URIs are inline);
//   - every <img> decoded (non-zero natural size) and there are at least `images` of them;
//   - it has at least `math` MathML equations, each rendered with a non-zero size, and
//     at least `svg` inline SVG drawings, each with a non-zero size;
//   - it holds the sections `ids` and at least `text` characters of text (never an empty page);
// and writes a full-page screenshot to <out>/<name>.png.
//
// Usage: node check.mjs <out dir> <spec.json>
//   spec: [{"name", "path", "images", "math", "svg", "text", "ids": [...]}, ...]
// Exit status 1 if any page fails; the last line is "docs check: N pages passed, M failed".

import { chromium } from 'playwright-core';
import { readFileSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const [out, specPath] = process.argv.slice(2);
const pages = JSON.parse(readFileSync(specPath, 'utf8'));
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu'],
});

async function check(spec) {
  const problems = [];
  const file = resolve(spec.path);
  const own = pathToFileURL(dirname(file)).href + '/';
  const context = await browser.newContext({ viewport: { width: 1100, height: 900 } });
  const page = await context.newPage();
  page.on('console', (m) => m.type() === 'error' && problems.push(`console error: ${m.text()}`));
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('request', (r) => {
    const url = r.url();
    if (!url.startsWith('data:') && !url.startsWith(own)) problems.push(`request outside the page's files: ${url}`);
  });
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} (${r.failure()?.errorText})`));
  try {
    const response = await page.goto(pathToFileURL(file).href, { waitUntil: 'load', timeout: 30000 });
    if (!response || !response.ok()) problems.push(`cannot load ${file}`);
    const dom = await page.evaluate(async () => {
      await Promise.all([...document.images].map((i) => i.decode().catch(() => {})));
      const size = (e) => { const b = e.getBoundingClientRect(); return b.width > 0 && b.height > 0; };
      return {
        images: [...document.images].map((i) => ({ src: i.getAttribute('src').slice(0, 40), ok: i.complete && i.naturalWidth > 0 && i.naturalHeight > 0 })),
        math: [...document.querySelectorAll('math')].map(size),
        svg: [...document.querySelectorAll('body svg')].filter((s) => !s.parentElement.closest('svg')).map(size),
        ids: [...document.querySelectorAll('[id]')].map((e) => e.id),
        text: document.body ? document.body.innerText.length : 0,
      };
    });
    const bad = dom.images.filter((i) => !i.ok);
    for (const i of bad) problems.push(`image not decoded: ${i.src}…`);
    if (dom.images.length < spec.images) problems.push(`${dom.images.length} images, expected at least ${spec.images}`);
    if (dom.math.length < spec.math) problems.push(`${dom.math.length} equations (MathML), expected at least ${spec.math}`);
    if (dom.math.some((ok) => !ok)) problems.push(`${dom.math.filter((ok) => !ok).length} equations rendered with no size`);
    if (dom.svg.length < spec.svg) problems.push(`${dom.svg.length} SVG drawings, expected at least ${spec.svg}`);
    if (dom.svg.some((ok) => !ok)) problems.push('an SVG drawing rendered with no size');
    for (const id of spec.ids) if (!dom.ids.includes(id)) problems.push(`no section #${id}`);
    if (dom.text < spec.text) problems.push(`${dom.text} characters of text, expected at least ${spec.text}`);
    await page.screenshot({ path: `${out}/${spec.name}.png`, fullPage: true });
    const summary = `${dom.images.length} images, ${dom.math.length} equations, ${dom.svg.length} SVG, ${dom.text} characters`;
    return { problems, summary };
  } catch (e) {
    problems.push(`failed to render: ${e.message}`);
    return { problems, summary: 'not rendered' };
  } finally {
    await context.close();
  }
}

let passed = 0;
let failed = 0;
for (const spec of pages) {
  const { problems, summary } = await check(spec);
  if (problems.length === 0) {
    passed += 1;
    console.log(`ok   ${spec.name}: ${spec.path} (${summary}; screenshot ${out}/${spec.name}.png)`);
  } else {
    failed += 1;
    console.log(`FAIL ${spec.name}: ${spec.path} (${summary})`);
    for (const p of problems) console.log(`       ${p}`);
  }
}
await browser.close();
console.log(`docs check: ${passed} pages passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
