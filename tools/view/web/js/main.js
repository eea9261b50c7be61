// isc-view's page: wires the API (docs/view.md) to the 3D view, the time plots, the image
// plane and the controls. Replay: a clock over the run, play/pause/speed/slider/next event.
// Live: server-sent events with the newest row; drawing happens once per animation frame
// with whatever arrived last, so a slow browser drops frames and nothing else.
import { ImagePlane } from './image_plane.js';
import { jointPlotSpecs, withDegrees } from './plot_math.js';
import { TimePlot } from './plots.js';
import { eventLabel, LatestOnly, nextEvent, Playback, previousEvent } from './timeline.js';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const DEG = 180 / Math.PI;
const report = { errors: [], steps: [] };
addEventListener('error', (e) => report.errors.push(String(e.message)));
addEventListener('unhandledrejection', (e) => report.errors.push(String(e.reason)));

async function getJson(path) {
  const r = await fetch(path, { cache: 'no-store' });
  if (!r.ok) throw new Error(`${path}: HTTP ${r.status}`);
  return r.json();
}

const PLOT_COLUMNS = ['lambda_1', 'lambda_2', 'lambda_3', 'lambda_u', 'f_1', 'f_2', 'f_3', 'tau_1', 'tau_2', 'tau_3', 'tau_4',
  'H', 'H_JL', 'H_S', 'H_C', 'H_traj', 'tank', 'q_1', 'q_2', 'q_3', 'q_4', 'q_5', 'q_6',
  'qc_1', 'qc_2', 'qc_3', 'qc_4', 'qc_5', 'qc_6', 'u', 'fault'];

function plotSpecs(scene) {
  const specs = [
    { id: 'lambda', title: 'operator commands', left: [1, 2, 3].map((i) => ({ key: `lambda_${i}`, label: `λ${i}` })),
      right: [{ key: 'lambda_u', label: 'λu', color: '#000', dash: [4, 3] }] },
    { id: 'force', title: 'cue f and rendered force τ (N)',
      left: [1, 2, 3].map((i) => ({ key: `f_${i}`, label: `f${i}` })).concat([1, 2, 3].map((i) => ({ key: `tau_${i}`, label: `τ${i}`, dash: [4, 3], color: ['#1f77b4', '#ff7f0e', '#2ca02c'][i - 1] }))),
      right: [{ key: 'tau_4', label: 'τ4 (N m)', color: '#7f7f7f', dash: [1, 2] }] },
    { id: 'cost', title: 'costs H at the current pose, ∫H du over the plan',
      left: [{ key: 'H', label: 'H' }, { key: 'H_JL', label: 'H_JL' }, { key: 'H_S', label: 'H_S' }, { key: 'H_C', label: 'H_C' }],
      right: [{ key: 'H_traj', label: '∫H du', color: '#000', dash: [1, 2] }] },
    { id: 'tank', title: 'PSPM reservoir (J)', left: [{ key: 'tank', label: 'tank', color: '#8c564b' }] },
  ];
  // Every joint of both arms against its limit band (plot_math.js jointPlotSpecs).
  for (const arm of ['gripper_arm', 'camera_arm']) specs.push(...jointPlotSpecs(arm, scene.joint_limits?.[arm]));
  return specs;
}

const FAULTS = ['none', 'vision_stale', 'vision_lost', 'haptic_link_lost', 'deadman_released', 'drive_fault', 'drive_link_lost',
  'non_finite_input', 'output_rejected', 'deadline_misses', 'estop', 'loop_stall', 'vision_bad_timestamp', 'haptic_delay',
  'write_failed', 'vision_untrusted', 'telemetry_lost', 'drive_delay'];

class Page {
  async start() {
    [this.status, this.scene, this.events] = await Promise.all([getJson('/api/status'), getJson('/api/scene'), getJson('/api/events')]);
    this.live = this.status.mode === 'live';
    $('source').textContent = this.live ? `live: ${this.status.ring}` : `replay: ${this.status.folder}`;
    try {
      const { CellView, LEGEND } = await import('./scene3d.js');
      this.view = new CellView($('view3d'), this.scene);
      $('legend3d').innerHTML = LEGEND.map(([c, n]) => `<span><i style="background:${c}"></i>${n}</span>`).join('');
      report.webgl = true;
    } catch (e) {
      report.webgl = false;
      report.errors.push(`3D view: ${e.message}`);
      $('view3d').textContent = `The 3D view needs WebGL: ${e.message}`;
    }
    this.image = new ImagePlane($('image'), $('image-note'));
    const box = { gripper_arm: $('joint-plots'), camera_arm: $('camera-joint-plots') };
    this.plots = plotSpecs(this.scene).map((spec) => new TimePlot(spec.small ? box[spec.arm] : $('plots'), spec, (t) => this.seek(t)));
    this.fetcher = new LatestOnly((t) => this.load(t));
    $('next').onclick = () => this.jump(nextEvent(this.events, this.t));
    $('prev').onclick = () => this.jump(previousEvent(this.events, this.t));
    this.renderEvents();
    if (this.live) await this.startLive(); else await this.startReplay();
    report.ready = true;
  }

  renderEvents() {
    $('events').innerHTML = '';
    for (const e of this.events) {
      const li = document.createElement('li');
      li.className = e.category;
      li.textContent = `${e.t.toFixed(2)} s  ${eventLabel(e)}`;
      li.onclick = () => this.jump(e);
      $('events').append(li);
    }
  }

  async startReplay() {
    const [series, planCosts] = await Promise.all([
      getJson(`/api/series?columns=${PLOT_COLUMNS.join(',')}&max=3000`), getJson('/api/plan_costs')]);
    withDegrees(series);
    if (planCosts.t) {
      const spec = { id: 'plan', title: 'costs along the plan (max over its samples)',
        left: [{ key: 'max_H_JL', label: 'max H_JL' }, { key: 'max_H_S', label: 'max H_S' }],
        right: [{ key: 'min_margin_rad', label: 'min joint margin (rad)', color: '#000', dash: [1, 2] }] };
      const plot = new TimePlot($('plots'), spec, (t) => this.seek(t));
      plot.setData(planCosts, this.events);
      this.plots.push(plot);
    }
    for (const p of this.plots) if (!p.series.t.length) p.setData(series, this.events);
    this.clock = new Playback(this.status.t_first, this.status.t_last);
    const slider = $('slider');
    slider.min = this.status.t_first;
    slider.max = this.status.t_last;
    slider.step = 0.001;
    slider.oninput = () => this.seek(Number(slider.value));
    $('play').onclick = () => {
      if (this.clock.playing) this.clock.pause(); else this.play();
      this.showControls();
    };
    $('speed').onchange = () => { this.clock.speed = Number($('speed').value); };
    document.body.classList.add('replay');
    await this.seek(params.has('t') ? Number(params.get('t')) : this.status.t_first);
  }

  /** Frames are asked for only while playing: an idle page costs nothing (and a headless test's virtual time runs freely). */
  play() {
    if (this.clock.playing) return;
    this.clock.play();
    let last = performance.now();
    const tick = () => {
      const now = performance.now();
      this.clock.advance(Math.min(0.25, Math.max(0, now - last) / 1000));  // a stalled tab resumes, it does not leap
      last = now;
      this.show(this.clock.t);
      if (this.clock.playing) requestAnimationFrame(tick); else this.showControls();
    };
    requestAnimationFrame(tick);
  }

  showControls() { $('play').textContent = this.clock.playing ? 'pause' : 'play'; }

  async seek(t) {
    if (this.live) return;
    const shown = this.clock.seek(t);
    return this.show(shown);
  }

  async jump(e) {
    if (!e) return;
    if (this.clock) this.clock.pause();
    if (this.clock) this.showControls();
    await this.seek(e.t);
  }

  /** The cursor moves at once; the pose and the row follow (one request in flight at most). */
  show(t) {
    this.t = t;
    $('slider').value = t;
    // One time axis for every plot (plan_costs.csv starts later than the telemetry).
    for (const p of this.plots) p.setCursor(t, [this.status.t_first, this.status.t_last]);
    return this.fetcher.request(t);
  }

  async load(t) {
    const [frame, pose] = await Promise.all([getJson(`/api/frame?t=${t}`), getJson(`/api/pose?t=${t}`)]);
    this.apply(frame, pose);
  }

  /** Everything the page shows for one row. */
  apply(frame, pose) {
    this.frame = frame;
    this.pose = pose;
    if (this.view) this.view.update(pose);
    this.image.update(pose.image);
    $('time').textContent = `t = ${frame.t.toFixed(3)} s   u = ${frame.u.toFixed(3)}`;
    $('fault').textContent = frame.fault ? `fault: ${FAULTS[frame.fault] ?? frame.fault}` : 'no fault';
    $('fault').className = frame.fault ? 'fault' : '';
    // The joints as shown, each cell also holding its value in rad (data-rad) for the tests.
    const cells = (title, values, id) => {
      $(id).innerHTML = `<th>${title}</th>` +
        values.map((v, i) => `<td data-joint="${i + 1}" data-rad="${v}">${(v * DEG).toFixed(2)}°</td>`).join('');
    };
    cells('gripper arm q', pose.q, 'readout-q');
    cells('camera arm qc', pose.qc, 'readout-qc');
    const f = [frame.f_1, frame.f_2, frame.f_3];
    $('readout-values').textContent = `λ = (${[frame.lambda_1, frame.lambda_2, frame.lambda_3].map((v) => v.toExponential(2)).join(', ')}), λu = ${frame.lambda_u.toFixed(2)}
f = (${f.map((v) => v.toFixed(2)).join(', ')}) N, |f| = ${Math.hypot(...f).toFixed(2)} N
τ = (${[frame.tau_1, frame.tau_2, frame.tau_3].map((v) => v.toFixed(2)).join(', ')}) N, ${frame.tau_4.toFixed(3)} N m
tank = ${frame.tank.toFixed(4)} J   H = ${frame.H.toExponential(2)}   ∫H du = ${frame.H_traj.toExponential(2)}
object: ${pose.object_source}${pose.trajectory ? '' : '   (no planned trajectory in this source)'}`;
  }

  async startLive() {
    document.body.classList.add('live');
    this.liveFrames = 0;
    this.liveTimes = [];
    // A test asks for N frames, drawn as they come, then the stream closes and the test ends.
    const limit = params.get('test') === 'live' ? Number(params.get('frames') ?? 30) : 0;
    this.liveDone = new Promise((resolve) => { this.finishLive = resolve; });
    let pending = null;
    const source = new EventSource('/api/live');
    source.addEventListener('frame', (e) => {
      pending = JSON.parse(e.data);
      this.liveFrames += 1;
      if (limit) {
        drawLatest();
        if (this.liveFrames >= limit) { source.close(); this.finishLive(); }
      }
    });
    source.addEventListener('status', (e) => {
      const s = JSON.parse(e.data);
      $('live-state').textContent = `${s.state}: ${s.detail} (received ${s.records_received}, lost ${s.records_lost}, attached ${s.attaches}×)`;
      $('live-state').className = s.state;
    });
    source.onerror = () => { if (source.readyState !== EventSource.CLOSED) $('live-state').textContent = 'isc-view is not answering'; };
    this.eventSource = source;
    const drawLatest = () => {
      if (!pending) return;
      const m = pending;
      pending = null;
      this.t = m.frame.t;
      this.apply(m.frame, m.pose);
      this.liveTimes.push({ t: m.frame.t, at: performance.now() });
      const first = this.plots[0]?.series.t?.[0] ?? m.frame.t;
      const window = [Math.max(m.frame.t - 60, Math.min(first, m.frame.t)), m.frame.t + 0.5];  // the last minute
      for (const p of this.plots) p.setCursor(m.frame.t, window);
    };
    // Once per animation frame, whatever arrived last: a slow browser drops frames.
    const draw = () => { drawLatest(); requestAnimationFrame(draw); };
    requestAnimationFrame(draw);
    const refresh = async () => {
      const from = (this.t ?? 0) - 60;
      const [series, events] = await Promise.all([
        getJson(`/api/series?columns=${PLOT_COLUMNS.join(',')}&from=${from}&max=2000`), getJson('/api/events')]);
      this.events = events;
      this.renderEvents();
      withDegrees(series);
      for (const p of this.plots) p.setData(series, events);
    };
    await refresh().catch(() => {});
    setInterval(() => refresh().catch(() => {}), 1000);
  }
}

/** What the page shows, written where a test can read it (the browser tests, docs/view.md). */
function snapshot(page, asked) {
  const q = [...document.querySelectorAll('#readout-q td')].map((td) => Number(td.dataset.rad));
  const qText = [...document.querySelectorAll('#readout-q td')].map((td) => td.textContent);
  const drawn = page.view ? page.view.drawnPoints('gripper_arm') : null;
  return { asked, t_shown: page.frame?.t ?? null, time_text: $('time').textContent, q_shown: q, q_text: qText,
    flange_drawn: drawn ? drawn[7] : null, slider: Number($('slider').value) };
}

async function runTest(page) {
  const mode = params.get('test');
  if (mode === 'steps') {
    for (const step of (params.get('steps') ?? '').split(',').filter(Boolean)) {
      if (step === 'next') {
        await page.jump(nextEvent(page.events, page.t));
      } else if (step.startsWith('play')) {
        // play:SPEED for ten animation frames, then pause: the clock must have moved.
        page.clock.speed = Number(step.split(':')[1] ?? 1);
        page.play();
        for (let k = 0; k < 10; k++) await new Promise((r) => requestAnimationFrame(r));
        page.clock.pause();
        await page.fetcher.request(page.clock.t);
      } else {
        await page.seek(Number(step));
      }
      await new Promise((r) => requestAnimationFrame(r));
      report.steps.push(snapshot(page, step));
    }
    report.events = page.events.length;
    report.plots = page.plots.length;
    // Which plots have data (a joint plot whose column is missing would be empty).
    report.plot_ids = page.plots.filter((p) => p.spec.left.some((d) => p.series[d.key]?.length)).map((p) => p.spec.id);
  } else if (mode === 'live') {
    await page.liveDone;
    const times = page.liveTimes;
    report.live = { frames_drawn: times.length, frames_received: page.liveFrames,
      t_first: times[0]?.t ?? null, t_last: times.at(-1)?.t ?? null,
      wall_s: times.length > 1 ? (times.at(-1).at - times[0].at) / 1000 : 0, state: $('live-state').textContent };
    report.steps.push(snapshot(page, 'live'));
  }
}

const page = new Page();
window.iscView = page;
page.start()
  .then(() => (params.has('test') ? runTest(page) : null))
  .catch((e) => report.errors.push(String(e.stack ?? e)))
  .finally(() => {
    if (params.has('test')) {
      $('isc-test-report').textContent = JSON.stringify(report);
      document.title = 'isc-view: test done';
    }
  });
