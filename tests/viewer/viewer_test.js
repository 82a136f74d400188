// Drives Debian's chromium (headless, through playwright-core) over a viewer
// page written by `forage view`, and checks what it draws and shows against
// expectations the C++ test read from the same replay file.
//
//   node viewer_test.js --html run.html --expect expect.json --screenshot shot.png
//
// Prints one line per check and closes with "N passed, M failed"; exits 1 on
// any failure.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { chromium } = require('playwright-core');

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
const expect = JSON.parse(fs.readFileSync(args.expect, 'utf8'));

let passed = 0, failed = 0, colourSamples = 0;
function check(ok, what, detail) {
  if (ok) ++passed; else ++failed;
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}${ok || detail === undefined ? '' : ': ' + detail}`);
}

function formatClock(seconds) {  // as the page shows it
  const s = Math.floor(seconds + 1e-9), m = Math.floor(s / 60), hours = Math.floor(m / 60);
  const mm = hours > 0 ? String(m % 60).padStart(2, '0') : String(m);
  return (hours > 0 ? hours + ':' : '') + mm + ':' + String(s % 60).padStart(2, '0');
}

function hexToRgb(hex) {
  return [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
}

// The canvas pixel whose centre is nearest (x, y) in CSS pixels.
async function pixel(page, x, y) {
  return page.evaluate(([x, y]) => {
    const canvas = document.getElementById('arena');
    const ratio = canvas.width / canvas.clientWidth;
    return Array.from(canvas.getContext('2d').getImageData(Math.floor(x * ratio), Math.floor(y * ratio), 1, 1).data);
  }, [x, y]);
}

// Seeks with the timeline control, as a person would.
async function seek(page, tick) {
  await page.locator('#timeline').fill(String(tick));
  await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
  return page.evaluate(() => window.forageViewer.state());
}

async function checkFrame(page, expected) {
  const drawn = await seek(page, expected.tick);
  const where = `t = ${expected.seconds} s`;
  check(drawn.tick === expected.tick, `${where}: seeks to tick ${expected.tick}`, drawn.tick);
  check(await page.textContent('#clock') === formatClock(expected.seconds), `${where}: clock shows ${formatClock(expected.seconds)}`,
        await page.textContent('#clock'));
  check(await page.textContent('#delivered') === String(expected.delivered), `${where}: delivered shows ${expected.delivered}`,
        await page.textContent('#delivered'));
  check(await page.textContent('#pheromone-count') === String(expected.pheromones), `${where}: ${expected.pheromones} pheromones`,
        await page.textContent('#pheromone-count'));
  check(await page.textContent('#left') === String(expected.left), `${where}: ${expected.left} resources left`,
        await page.textContent('#left'));
  check(drawn.robots.length === expected.robots.length, `${where}: ${expected.robots.length} robots drawn`, drawn.robots.length);
  let misplaced = 0, wrongState = 0;
  drawn.robots.forEach((robot, i) => {
    const want = expected.robots[i];
    if (Math.abs(robot.x - want.x) > 1e-6 || Math.abs(robot.y - want.y) > 1e-6) ++misplaced;
    if (robot.state !== want.state || robot.strategy !== want.strategy) ++wrongState;
  });
  check(misplaced === 0, `${where}: every robot drawn where the replay has it`, `${misplaced} misplaced`);
  check(wrongState === 0, `${where}: every robot's state and strategy as in the replay`, `${wrongState} wrong`);
  // The canvas really has each lone robot's colour at its place (beside the
  // centre, away from its heading line and any carried resource).
  const radius = Math.max(5, expect.robot_radius * drawn.scale);
  let sampled = 0, wrongColour = 0;
  for (const robot of drawn.robots) {
    if (!robot.visible) continue;
    const crowded = drawn.robots.some((other) => other !== robot && Math.hypot(other.px - robot.px, other.py - robot.py) < 3 * radius);
    if (crowded) continue;
    const heading = expected.robots[robot.robot].heading;
    const rgba = await pixel(page, robot.px - 0.7 * radius * Math.cos(heading + 0.9), robot.py + 0.7 * radius * Math.sin(heading + 0.9));
    const want = hexToRgb(robot.colour);
    ++sampled;
    if (want.some((c, k) => Math.abs(c - rgba[k]) > 40)) ++wrongColour;
  }
  check(wrongColour === 0, `${where}: ${sampled} lone robots have their colour on the canvas`, `${wrongColour} wrong`);
  colourSamples += sampled;
}

(async () => {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'forage-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.FORAGE_CHROMIUM || '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1280, height: 900 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  try {
    const page = await context.newPage();
    const errors = [], requests = [];
    page.on('console', (message) => { if (message.type() === 'error') errors.push(message.text()); });
    page.on('pageerror', (error) => errors.push(String(error)));
    page.on('request', (request) => { if (!request.url().startsWith('file:')) requests.push(request.url()); });
    const url = 'file://' + path.resolve(args.html);
    await page.goto(url);
    await page.waitForFunction(() => window.forageViewer !== undefined, null, { timeout: 30000 });
    const info = await page.evaluate(() => ({ frames: window.forageViewer.frameCount, last: window.forageViewer.lastTick }));
    check(info.frames === expect.frames, `${expect.frames} frames loaded`, info.frames);
    check(info.last === expect.last_tick, `last frame at tick ${expect.last_tick}`, info.last);

    for (const frame of expect.checks) await checkFrame(page, frame);
    check(colourSamples > 0, 'some robots stood alone to have their colour checked', colourSamples);

    // Frame stepping.
    const first = expect.checks[1];
    await seek(page, first.tick);
    await page.click('#step-forward');
    let now = await page.evaluate(() => window.forageViewer.redraw());
    check(now.tick === first.tick + expect.frame_every_ticks, 'step forward moves one frame', now.tick);
    await page.keyboard.press('ArrowLeft');
    now = await page.evaluate(() => window.forageViewer.redraw());
    check(now.tick === first.tick, 'step back (arrow key) returns', now.tick);

    // Play and pause at a chosen speed.
    await page.selectOption('#speed', '60');
    await page.click('#play');
    await page.waitForTimeout(600);
    const playing = await page.evaluate(() => window.forageViewer.playing());
    await page.click('#play');
    await page.waitForFunction(() => !window.forageViewer.playing(), null, { timeout: 30000 });
    const paused = await page.evaluate(() => window.forageViewer.redraw());
    check(playing && paused.tick > first.tick, 'play advances the clock', `${paused.tick} vs ${first.tick}`);
    await page.waitForTimeout(300);
    const still = await page.evaluate(() => window.forageViewer.redraw());
    check(still.tick === paused.tick, 'pause stops it', `${still.tick} vs ${paused.tick}`);

    // Colouring by state or by ADMA strategy, with the legend to match.
    if (expect.adma) {
      await page.check('#colour-state');
      let legend = await page.textContent('#legend');
      check((await page.evaluate(() => window.forageViewer.redraw())).colourBy === 'state' && legend.includes('searching'),
            'colour by state, legend lists the states', legend);
      await page.check('#colour-strategy');
      legend = await page.textContent('#legend');
      check((await page.evaluate(() => window.forageViewer.redraw())).colourBy === 'strategy' && legend.includes('CPFA_c'),
            'colour by ADMA strategy, legend lists both strategies', legend);
    }
    const legend = await page.textContent('#legend');
    for (const word of ['carried resource', 'resource', 'pheromone', 'trail', 'nest'])
      check(legend.includes(word), `legend has ${word}`);

    // Zoom and pan.
    await page.click('#zoom-fit');
    const fitted = await page.evaluate(() => window.forageViewer.redraw());
    await page.click('#zoom-in');
    const zoomed = await page.evaluate(() => window.forageViewer.redraw());
    check(Math.abs(zoomed.scale / fitted.scale - 1.5) < 1e-9, 'zoom in scales by 1.5', zoomed.scale / fitted.scale);
    check(/^\d+ c?m$/.test(zoomed.scaleLabel), 'scale bar labelled in metres', zoomed.scaleLabel);
    const box = await page.locator('#arena').boundingBox();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.wheel(0, -300);
    await page.waitForTimeout(100);
    const wheeled = await page.evaluate(() => window.forageViewer.redraw());
    check(wheeled.scale > zoomed.scale, 'the wheel zooms', wheeled.scale);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 80, box.y + box.height / 2 + 40, { steps: 4 });
    await page.mouse.up();
    const panned = await page.evaluate(() => window.forageViewer.redraw());
    const dx = panned.robots[0].px - wheeled.robots[0].px, dy = panned.robots[0].py - wheeled.robots[0].py;
    check(Math.abs(dx - 80) < 1.5 && Math.abs(dy - 40) < 1.5, 'dragging pans the arena with the pointer', `${dx}, ${dy}`);
    await page.dblclick('#arena');
    const refitted = await page.evaluate(() => window.forageViewer.redraw());
    check(Math.abs(refitted.scale - fitted.scale) < 1e-9, 'double-click fits the arena again', refitted.scale);

    // The chart seeks: a click at half its plot width is half the run.
    const chartBox = await page.locator('#chart').boundingBox();
    await page.mouse.click(chartBox.x + 46 + (chartBox.width - 58) / 2, chartBox.y + chartBox.height / 2);
    const charted = await page.evaluate(() => window.forageViewer.redraw());
    const halfway = expect.duration_ticks / 2;
    check(Math.abs(charted.tick - halfway) <= expect.duration_ticks / 200, 'clicking the chart seeks there', charted.tick);

    // Drawing time, for the report (not a pass/fail figure).
    const times = await page.evaluate(() => {
      const samples = [];
      for (let i = 0; i < 40; ++i) { window.forageViewer.seekSeconds(60 + i); samples.push(window.forageViewer.state().milliseconds); }
      samples.sort((a, b) => a - b);
      return samples[samples.length >> 1];
    });
    console.log(`info median draw time ${times.toFixed(2)} ms for ${expect.robots} robots`);

    if (args.screenshot) {
      await page.click('#zoom-fit');
      await seek(page, expect.checks[expect.checks.length - 1].tick);
      await page.screenshot({ path: args.screenshot });
      check(fs.statSync(args.screenshot).size > 10000, 'screenshot written');
    }
    check(errors.length === 0, 'no console errors', errors.join(' | '));
    check(requests.length === 0, 'no network requests', requests.join(' '));
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  console.log(`viewer: ${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
})().catch((error) => {
  console.error(error);
  process.exit(1);
});
