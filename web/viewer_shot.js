// node web/viewer_shot.js URL OUT.png RESULT.json: opens a talus report in headless Chromium
// (Debian's /usr/bin/chromium or $TALUS_CHROMIUM, driven by playwright-core; WebGL by SwiftShader,
// no GPU), waits for the viewer that URL's #view=<case anchor> names, screenshots its canvas into
// OUT.png and the first time-axis figure with its cursor into OUT-plot.png, then presses play,
// waits, pauses, and writes RESULT.json: the console errors and warnings, uncaught exceptions, the
// viewer's time before and after playing, the plot cursors' state, and where that figure's picture
// and its screenshot are on the page.
'use strict';
const fs = require('fs');
const { chromium } = require('playwright-core');

async function main() {
  const [url, out, result] = process.argv.slice(2);
  if (!url || !out || !result) {
    console.error('usage: node viewer_shot.js URL OUT.png RESULT.json');
    process.exit(64);
  }
  const id = (/[#&]view=([^&]+)/.exec(url) || [])[1];
  if (!id) throw new Error('the URL names no #view=<case anchor>');
  const browser = await chromium.launch({
    executablePath: process.env.TALUS_CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
  });
  const report = { errors: [], warnings: [] };
  try {
    const page = await browser.newPage({ viewport: { width: 1400, height: 1000 }, deviceScaleFactor: 1 });
    page.on('console', (m) => {
      if (m.type() === 'error') report.errors.push(m.text());
      else if (m.type() === 'warning') report.warnings.push(m.text());
    });
    page.on('pageerror', (e) => report.errors.push('uncaught: ' + e.message));
    await page.goto(url);
    const root = `#viewer-${decodeURIComponent(id)}`;
    await page.waitForSelector(`${root}[data-ready="true"]`, { state: 'attached', timeout: Number(process.env.TALUS_VIEWER_TIMEOUT_MS || 120000) });
    report.webgl = await page.evaluate(() => {
      const gl = document.createElement('canvas').getContext('webgl2') || document.createElement('canvas').getContext('webgl');
      return gl ? gl.getParameter(gl.RENDERER) : null;
    });
    report.t_before = await page.evaluate((k) => window.talusViewer.viewers[k].t, decodeURIComponent(id));
    report.cursors = await page.evaluate(() => Array.from(document.querySelectorAll('.plot-cursor')).filter((c) => c.style.display === 'block').length);
    // the first time-axis figure, its cursor at the viewer's time: the picture's box on the page,
    // its SVG and natural width, and a screenshot from whole pixels at its top left corner
    report.plot = await page.evaluate(() => {
      const wrap = document.querySelector('.plot-wrap');
      if (!wrap) return null;
      wrap.scrollIntoView();
      const img = wrap.querySelector('img'), r = img.getBoundingClientRect();
      const fig = window.talusPlots[wrap.dataset.figure];
      return { svg: img.getAttribute('src'), left: r.left, top: r.top, width: r.width, height: r.height, natural_width: fig.width,
               clip: { x: Math.floor(r.left), y: Math.floor(r.top), width: Math.ceil(r.width), height: Math.ceil(r.height) } };
    });
    if (report.plot) await page.screenshot({ path: out.replace(/\.png$/, '') + '-plot.png', clip: report.plot.clip });
    // hovering the first time-axis figure in the middle of its first panel shows a tip with values
    report.hover = await page.evaluate(() => {
      const wrap = document.querySelector('.plot-wrap');
      if (!wrap) return null;
      wrap.scrollIntoView();
      const fig = window.talusPlots[wrap.dataset.figure], p = fig.panels.find((q) => q.time);
      const img = wrap.querySelector('img'), r = img.getBoundingClientRect(), k = img.clientWidth / fig.width;
      return { x: r.left + (p.box[0] + p.box[2] / 2) * k, y: r.top + (p.box[1] + p.box[3] / 2) * k };
    });
    if (report.hover) {
      await page.mouse.move(report.hover.x, report.hover.y);
      report.tip = await page.evaluate(() => document.querySelector('.plot-wrap .plot-tip').innerText);
    }
    // the page's pixels where the canvas is (its box rounded to whole pixels, its drawing-buffer size)
    const box = await page.locator(`${root} canvas`).evaluate((c) => {
      c.scrollIntoView();
      const r = c.getBoundingClientRect();
      return { x: Math.round(r.left), y: Math.round(r.top), width: c.width, height: c.height };
    });
    await page.screenshot({ path: out, clip: box });
    await page.click(`${root} button.play`);
    await page.waitForTimeout(200);
    await page.click(`${root} button.pause`);
    report.t_after = await page.evaluate((k) => window.talusViewer.viewers[k].t, decodeURIComponent(id));
  } catch (e) {
    report.errors.push('viewer_shot: ' + e.message);
  } finally {
    await browser.close();
    fs.writeFileSync(result, JSON.stringify(report, null, 1) + '\n');
  }
  console.log(`${out}: ${report.errors.length} console errors, ${report.warnings.length} warnings, WebGL ${report.webgl}`);
}

main().catch((e) => {
  console.error('viewer_shot: ' + (e && e.stack ? e.stack : e));
  process.exit(2);
});
