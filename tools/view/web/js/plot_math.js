// The arithmetic of the time plots: ranges, ticks, the joint-limit bands and the image
// plane's box. Pure, tested with `node --test`.

/** [min, max] over the finite values of several series, padded by 5 %; a flat series gets ±1 (or ±10 %). */
export function valueRange(seriesList, extra = []) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const s of seriesList) {
    for (const v of s) {
      if (v === null || !Number.isFinite(v)) continue;
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
  }
  for (const v of extra) {
    if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  }
  if (!Number.isFinite(lo)) return [-1, 1];
  if (lo === hi) {
    const d = lo === 0 ? 1 : Math.abs(lo) * 0.1;
    return [lo - d, hi + d];
  }
  const pad = 0.05 * (hi - lo);
  return [lo - pad, hi + pad];
}

/** About `count` round tick values covering [lo, hi] (steps of 1, 2 or 5 × 10^k). */
export function niceTicks(lo, hi, count = 5) {
  if (!(hi > lo)) return [lo];
  const raw = (hi - lo) / Math.max(1, count);
  const power = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw) ?? 10 * power;
  const ticks = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) ticks.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return ticks;
}

/** A tick's text: few digits, exponent form for very small or large values. */
export function tickLabel(v) {
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a < 1e-3 || a >= 1e5) return v.toExponential(0);
  return Number(v.toPrecision(3)).toString();
}

/**
 * The joint-limit picture of joint i (0-based): the hard limits, and the cost bands of
 * width q_th inside them (eq. 18: H_JL is zero between the bands), rad.
 */
export function jointBands(limits, i) {
  const lower = limits.lower[i];
  const upper = limits.upper[i];
  const band = limits.band ? limits.band[i] : 0;
  return { lower, upper, lowerBand: [lower, lower + band], upperBand: [upper - band, upper] };
}

/** Normalised image point → pixel in a square of `size` px showing ±(halfFov × margin). */
export function imageToPixel(x, y, halfFov, size, margin = 1.15) {
  const extent = halfFov * margin;
  return [((x + extent) / (2 * extent)) * size, ((y + extent) / (2 * extent)) * size];
}

/** Whether a normalised image point is inside the field of view. */
export function inView(p, halfFov) {
  return Array.isArray(p) && p.every((v) => v !== null && Number.isFinite(v)) && Math.abs(p[0]) < halfFov && Math.abs(p[1]) < halfFov;
}

const DEG = 180 / Math.PI;

/** The arms whose joints are plotted: the telemetry column prefix and the joint symbol. */
export const JOINT_ARMS = {
  gripper_arm: { column: 'q', symbol: 'q', name: 'gripper arm' },
  camera_arm: { column: 'qc', symbol: 'qc', name: 'camera arm' },
};

/**
 * The six joint plots of one arm (deg), from /api/scene's joint_limits[arm] ({lower, upper,
 * margin?, band?}, rad): every joint against its hard limits (red). The gripper arm: the
 * joint-limit cost's band of width q_th inside each limit (orange, eq. 18). The camera arm has no
 * joint-limit cost: its soft limits, limit ∓ margin (where the camera servo's velocity damper
 * stops the joint, dashed), with the strip between them and the hard limit shaded.
 * Series keys are `${column}deg_${i}` (withDegrees makes them from the rad columns).
 */
export function jointPlotSpecs(arm, limits) {
  const { column, symbol, name } = JOINT_ARMS[arm];
  const specs = [];
  for (let i = 0; i < 6; i++) {
    const spec = { id: `${column}${i + 1}`, arm, small: true, title: `${name} ${symbol}${i + 1} (deg) and its limits`,
      left: [{ key: `${column}deg_${i + 1}`, label: `${symbol}${i + 1}`, color: arm === 'camera_arm' ? '#9467bd' : '#2f6fdf' }] };
    if (limits) {
      const b = jointBands(limits, i);
      spec.lines = [{ value: b.lower * DEG, color: '#d62728' }, { value: b.upper * DEG, color: '#d62728' }];
      if (arm === 'gripper_arm') {
        spec.bands = [
          { from: b.lowerBand[0] * DEG, to: b.lowerBand[1] * DEG, color: 'rgba(255,165,0,0.25)' },
          { from: b.upperBand[0] * DEG, to: b.upperBand[1] * DEG, color: 'rgba(255,165,0,0.25)' }];
      } else {
        const margin = limits.margin ? limits.margin[i] : 0;
        const soft = [b.lower + margin, b.upper - margin];
        spec.lines.push({ value: soft[0] * DEG, color: '#d62728', dash: [4, 3] }, { value: soft[1] * DEG, color: '#d62728', dash: [4, 3] });
        spec.bands = [
          { from: b.lower * DEG, to: soft[0] * DEG, color: 'rgba(214,39,40,0.15)' },
          { from: soft[1] * DEG, to: b.upper * DEG, color: 'rgba(214,39,40,0.15)' }];
      }
    }
    specs.push(spec);
  }
  return specs;
}

/** Adds `${prefix}deg_${i}` (degrees) beside every `${prefix}_${i}` (rad) column of both arms. */
export function withDegrees(series) {
  for (const { column } of Object.values(JOINT_ARMS)) {
    for (let i = 1; i <= 6; i++) {
      const v = series[`${column}_${i}`];
      if (v) series[`${column}deg_${i}`] = v.map((x) => (x === null ? null : x * DEG));
    }
  }
  return series;
}
