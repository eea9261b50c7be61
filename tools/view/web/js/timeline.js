// Time on the page: the nearest sample to a time, the next and previous event, and the
// replay clock (play, pause, speed). Pure functions and a small class: no DOM, no fetch,
// so `node --test` checks them (tests/tools/view/page/).

/** Index of the sample of `times` (increasing, s) nearest to t; the earlier of two equals; -1 when empty. */
export function nearestIndex(times, t) {
  const n = times.length;
  if (n === 0 || !Number.isFinite(t)) return -1;
  let lo = 0;
  let hi = n;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (times[mid] < t) lo = mid + 1;
    else hi = mid;
  }
  if (lo === n) return n - 1;
  if (lo > 0 && t - times[lo - 1] <= times[lo] - t) return lo - 1;
  return lo;
}

/** The first event strictly after t (a small tolerance, so a jump lands on an event and the next jump leaves it). */
export function nextEvent(events, t, tolerance = 1e-6) {
  return events.find((e) => e.t > t + tolerance) ?? null;
}

/** The last event strictly before t. */
export function previousEvent(events, t, tolerance = 1e-6) {
  let found = null;
  for (const e of events) if (e.t < t - tolerance) found = e;
  return found;
}

/** What an event is called on the page: faults by name, the rest in words. */
export function eventLabel(e) {
  switch (e.kind) {
    case 'constraint': return e.value === 1 ? 'first constraint' : 'constraint';
    case 'cue_peak': return `cue peak ${Number(e.value).toFixed(1)} N`;
    case 'end': return 'end';
    default: return e.kind.replaceAll('_', ' ');
  }
}

/** The replay clock: run time t (s) within [start, end], advanced by wall time × speed while playing. */
export class Playback {
  constructor(start, end) {
    this.start = start;
    this.end = end;
    this.t = start;
    this.speed = 1;
    this.playing = false;
  }

  seek(t) {
    this.t = Math.min(this.end, Math.max(this.start, t));
    return this.t;
  }

  play() {
    if (this.t >= this.end) this.t = this.start;  // play again from the start, like a video
    this.playing = true;
  }

  pause() { this.playing = false; }

  /** Advances by `wallSeconds`; stops at the end. Returns the new t. */
  advance(wallSeconds) {
    if (!this.playing) return this.t;
    this.t = Math.min(this.end, this.t + wallSeconds * this.speed);
    if (this.t >= this.end) this.playing = false;
    return this.t;
  }
}

/**
 * At most one request in flight; a newer wish replaces an older one that has not started
 * (a slow answer drops the frames in between, never queues them). request() resolves once
 * its wish, or one made after it, has been served.
 */
export class LatestOnly {
  constructor(run) {
    this.run = run;
    this.busy = false;
    this.pending = undefined;
    this.waiters = [];
    this.dropped = 0;
  }

  request(arg) {
    return new Promise((resolve, reject) => {
      if (this.pending !== undefined) this.dropped += 1;
      this.pending = arg;
      this.waiters.push({ resolve, reject });
      if (!this.busy) this.drain();
    });
  }

  async drain() {
    this.busy = true;
    while (this.pending !== undefined) {
      const arg = this.pending;
      const waiters = this.waiters;
      this.pending = undefined;
      this.waiters = [];
      try {
        await this.run(arg);
        for (const w of waiters) w.resolve();
      } catch (e) {
        for (const w of waiters) w.reject(e);
      }
    }
    this.busy = false;
  }
}
