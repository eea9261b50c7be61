// The page's clock and event navigation (tools/view/web/js/timeline.js), in Node's own runner.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { eventLabel, LatestOnly, nearestIndex, nextEvent, Playback, previousEvent } from '../../../../tools/view/web/js/timeline.js';

test('nearestIndex finds the nearest sample, the earlier of two equals', () => {
  const t = [0, 0.1, 0.2, 0.3];
  assert.equal(nearestIndex(t, -1), 0);
  assert.equal(nearestIndex(t, 0.14), 1);
  assert.equal(nearestIndex(t, 0.16), 2);
  assert.equal(nearestIndex(t, 0.25), 2);
  assert.equal(nearestIndex(t, 7), 3);
  assert.equal(nearestIndex([], 1), -1);
  assert.equal(nearestIndex(t, NaN), -1);
});

test('next and previous event step over the event the cursor is on', () => {
  const events = [{ t: 1, kind: 'constraint', value: 1 }, { t: 2, kind: 'cue_peak', value: 4.04 }, { t: 5, kind: 'end' }];
  assert.equal(nextEvent(events, 0).t, 1);
  assert.equal(nextEvent(events, 1).t, 2);  // on an event: the next one
  assert.equal(nextEvent(events, 5), null);
  assert.equal(previousEvent(events, 2).t, 1);
  assert.equal(previousEvent(events, 1), null);
  assert.equal(eventLabel(events[0]), 'first constraint');
  assert.equal(eventLabel(events[1]), 'cue peak 4.0 N');
  assert.equal(eventLabel({ kind: 'vision_stale' }), 'vision stale');
});

test('the replay clock plays at its speed, stops at the end and plays again from the start', () => {
  const clock = new Playback(0, 10);
  assert.equal(clock.advance(1), 0);  // paused: nothing moves
  clock.play();
  clock.speed = 2;
  assert.equal(clock.advance(1.5), 3);
  assert.equal(clock.seek(-4), 0);
  assert.equal(clock.seek(42), 10);
  clock.seek(9);
  clock.advance(5);
  assert.equal(clock.t, 10);
  assert.equal(clock.playing, false);
  clock.play();
  assert.equal(clock.t, 0);
});

test('LatestOnly keeps one request in flight and drops the wishes in between', async () => {
  const served = [];
  let release;
  const gate = new Promise((r) => { release = r; });
  const latest = new LatestOnly(async (x) => { served.push(x); if (x === 1) await gate; });
  const first = latest.request(1);
  const second = latest.request(2);
  const third = latest.request(3);
  release();
  await Promise.all([first, second, third]);
  assert.deepEqual(served, [1, 3]);
  assert.equal(latest.dropped, 1);
});

test('LatestOnly passes a failure to the wishes it served', async () => {
  const latest = new LatestOnly(async () => { throw new Error('offline'); });
  await assert.rejects(latest.request(1), /offline/);
  assert.equal(latest.busy, false);
});
