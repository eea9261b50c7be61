// The time plots' and the image plane's arithmetic (tools/view/web/js/plot_math.js).
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { imageToPixel, inView, jointBands, niceTicks, tickLabel, valueRange } from '../../../../tools/view/web/js/plot_math.js';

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
