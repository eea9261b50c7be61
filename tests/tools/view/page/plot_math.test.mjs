// The time plots' and the image plane's arithmetic (tools/view/web/js/plot_math.js).
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { imageToPixel, inView, jointBands, jointPlotSpecs, niceTicks, tickLabel, valueRange, withDegrees } from '../../../../tools/view/web/js/plot_math.js';

test('valueRange pads, skips nulls and NaN, and widens a flat series', () => {
  assert.deepEqual(valueRange([[0, 10]]), [-0.5, 10.5]);
  assert.deepEqual(valueRange([[null, NaN, 2, 2]]), [1.8, 2.2]);
  assert.deepEqual(valueRange([[0, 0]]), [-1, 1]);
  assert.deepEqual(valueRange([]), [-1, 1]);
  const [lo, hi] = valueRange([[0, 1]], [-3]);
  assert.ok(lo < -3 && hi > 1);
});

test('niceTicks are round steps inside the range', () => {
  assert.deepEqual(niceTicks(0, 10, 5), [0, 2, 4, 6, 8, 10]);
  const small = niceTicks(-0.0031, 0.0042, 4);
  assert.ok(small.every((v) => v >= -0.0031 && v <= 0.0042));
  assert.ok(small.includes(0));
  assert.equal(tickLabel(0), '0');
  assert.equal(tickLabel(0.00001), '1e-5');
  assert.equal(tickLabel(12.345), '12.3');
});

test('jointBands puts the cost band of width q_th inside each limit', () => {
  const limits = { lower: [-2, -1], upper: [2, 1], band: [0.25, 0.5] };
  assert.deepEqual(jointBands(limits, 1), { lower: -1, upper: 1, lowerBand: [-1, -0.5], upperBand: [0.5, 1] });
  assert.deepEqual(jointBands({ lower: [0], upper: [1] }, 0).upperBand, [1, 1]);  // no band given
});

test('the image plane maps the field of view into the square and tells what is in view', () => {
  const [x0, y0] = imageToPixel(-0.6, -0.6, 0.6, 230, 1.15);
  const [x1] = imageToPixel(0.6, 0.6, 0.6, 230, 1.15);
  assert.ok(Math.abs(imageToPixel(0, 0, 0.6, 230)[0] - 115) < 1e-9);
  assert.ok(x0 > 0 && y0 > 0 && x1 < 230);
  assert.equal(inView([0.1, -0.5], 0.6), true);
  assert.equal(inView([0.7, 0], 0.6), false);
  assert.equal(inView(null, 0.6), false);
  assert.equal(inView([null, 0], 0.6), false);
});

const DEG = 180 / Math.PI;
const close = (a, b) => Math.abs(a - b) < 1e-9;
// The limits as isc-sim writes them into scene.json (and /api/scene serves them): one per joint.
const limits = (band) => ({ lower: [-2.9, -3.3, -0.5, -3.3, -2.1, -6.2], upper: [2.9, 0.78, 4.4, 3.3, 2.1, 6.2],
  margin: Array(6).fill(0.035), band: Array(6).fill(band) });

test('both arms have six joint plots, keyed by their telemetry columns (q_*, qc_*)', () => {
  const gripper = jointPlotSpecs('gripper_arm', limits(0.26));
  const camera = jointPlotSpecs('camera_arm', limits(0));
  assert.deepEqual(gripper.map((s) => s.left[0].key), [1, 2, 3, 4, 5, 6].map((i) => `qdeg_${i}`));
  assert.deepEqual(camera.map((s) => s.left[0].key), [1, 2, 3, 4, 5, 6].map((i) => `qcdeg_${i}`));
  assert.deepEqual(camera.map((s) => s.id), ['qc1', 'qc2', 'qc3', 'qc4', 'qc5', 'qc6']);
  assert.ok(camera.every((s) => s.arm === 'camera_arm' && s.small && /camera arm qc\d/.test(s.title)));
  assert.ok(gripper.every((s) => s.arm === 'gripper_arm' && /gripper arm q\d/.test(s.title)));
});

test("the gripper arm's joints: hard limits and the joint-limit cost's band inside them", () => {
  const s = jointPlotSpecs('gripper_arm', limits(0.25))[1];
  assert.deepEqual(s.lines.map((l) => l.value), [-3.3 * DEG, 0.78 * DEG]);
  assert.ok(close(s.bands[0].from, -3.3 * DEG) && close(s.bands[0].to, (-3.3 + 0.25) * DEG));
  assert.ok(close(s.bands[1].from, (0.78 - 0.25) * DEG) && close(s.bands[1].to, 0.78 * DEG));
});

test("the camera arm's joints: hard limits, soft limits (limit -/+ margin, dashed) and the strip between", () => {
  const s = jointPlotSpecs('camera_arm', limits(0))[2];
  const solid = s.lines.filter((l) => !l.dash).map((l) => l.value);
  const dashed = s.lines.filter((l) => l.dash).map((l) => l.value);
  assert.deepEqual(solid, [-0.5 * DEG, 4.4 * DEG]);
  assert.ok(close(dashed[0], (-0.5 + 0.035) * DEG) && close(dashed[1], (4.4 - 0.035) * DEG));
  assert.ok(close(s.bands[0].from, -0.5 * DEG) && close(s.bands[0].to, dashed[0]));
  assert.ok(close(s.bands[1].from, dashed[1]) && close(s.bands[1].to, 4.4 * DEG));
  // No margin given: the soft limits are the hard ones. No limits at all: the joint alone.
  const bare = jointPlotSpecs('camera_arm', { lower: [-1, -1, -1, -1, -1, -1], upper: [1, 1, 1, 1, 1, 1] })[0];
  assert.deepEqual(bare.lines.map((l) => l.value), [-DEG, DEG, -DEG, DEG]);
  const none = jointPlotSpecs('camera_arm', undefined)[0];
  assert.equal(none.lines, undefined);
  assert.equal(none.bands, undefined);
});

test('withDegrees converts both arms\' joint columns and keeps nulls', () => {
  const series = withDegrees({ t: [0, 1], q_1: [Math.PI, null], qc_6: [-Math.PI / 2, 0], f_1: [1, 2] });
  assert.deepEqual(series.qdeg_1, [180, null]);
  assert.deepEqual(series.qcdeg_6, [-90, 0]);
  assert.equal(series.f_1deg, undefined);
  assert.equal(series.qcdeg_1, undefined);
});
