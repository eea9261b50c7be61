// Time plots on a 2D canvas that follow the cursor: series on a left and an optional right
// axis, shaded bands (joint limits), fault and event markers, and a legend in its own strip
// above the data so it never hides any of it.
import { niceTicks, tickLabel, valueRange } from './plot_math.js';

const COLORS = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#17becf', '#7f7f7f'];

export class TimePlot {
  /**
   * spec: {title, left: [{key, label, color?, dash?}], right?: [...], rightLabel?, leftLabel?,
   *        bands?: [{from, to, color}], lines?: [{value, color, dash?}], fixedRange?: [lo, hi]}
   */
  constructor(container, spec, onSeek) {
    this.spec = spec;
    this.box = document.createElement('div');
    this.box.className = 'plot';
    this.canvas = document.createElement('canvas');
    this.box.append(this.canvas);
    container.append(this.box);
    this.series = { t: [] };
    this.events = [];
    this.cursor = null;
    this.window = null;
    this.canvas.addEventListener('click', (ev) => {
      const r = this.canvas.getBoundingClientRect();
      const t = this.timeAt(ev.clientX - r.left);
      if (t !== null) onSeek(t);
    });
  }

  setData(series, events) {
    this.series = series;
    this.events = events;
  }

  setCursor(t, window = null) {
    this.cursor = t;
    this.window = window;
    this.draw();
  }

  layout() {
    const w = this.canvas.clientWidth;
    const h = this.canvas.clientHeight;
    const legendH = 16;
    return { w, h, x0: 52, x1: w - 52  /* the same for every plot, so their times line up */, y0: 18 + legendH, y1: h - 18, legendY: 14 };
  }

  timeRange() {
    const t = this.series.t ?? [];
    if (this.window) return this.window;
    return t.length ? [t[0], t[t.length - 1] > t[0] ? t[t.length - 1] : t[0] + 1] : [0, 1];
  }

  timeAt(px) {
    const L = this.layout();
    const [a, b] = this.timeRange();
    if (px < L.x0 || px > L.x1) return null;
    return a + ((px - L.x0) / (L.x1 - L.x0)) * (b - a);
  }

  draw() {
    const c = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    if (c.width !== Math.round(c.clientWidth * dpr) || c.height !== Math.round(c.clientHeight * dpr)) {
      c.width = Math.round(c.clientWidth * dpr);
      c.height = Math.round(c.clientHeight * dpr);
    }
    const g = c.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    const L = this.layout();
    g.clearRect(0, 0, L.w, L.h);
    const t = this.series.t ?? [];
    const [ta, tb] = this.timeRange();
    const X = (v) => L.x0 + ((v - ta) / (tb - ta)) * (L.x1 - L.x0);
    const axis = (defs, extra) => {
      const present = defs.filter((d) => this.series[d.key]);
      return { present, range: this.spec.fixedRange ?? valueRange(present.map((d) => this.series[d.key]), extra) };
    };
    const bandValues = (this.spec.bands ?? []).flatMap((b) => [b.from, b.to]).concat((this.spec.lines ?? []).map((l) => l.value));
    const left = axis(this.spec.left, bandValues);
    const right = this.spec.right ? axis(this.spec.right, []) : null;
    const Y = (range) => (v) => L.y1 - ((v - range[0]) / (range[1] - range[0])) * (L.y1 - L.y0);
    const yl = Y(left.range);

    // Bands and limit lines first: the data goes over them.
    g.save();
    g.beginPath();
    g.rect(L.x0, L.y0, L.x1 - L.x0, L.y1 - L.y0);
    g.clip();
    for (const b of this.spec.bands ?? []) {
      g.fillStyle = b.color;
      g.fillRect(L.x0, yl(b.to), L.x1 - L.x0, yl(b.from) - yl(b.to));
    }
    for (const l of this.spec.lines ?? []) {
      g.strokeStyle = l.color;
      g.setLineDash(l.dash ?? []);
      g.beginPath();
      g.moveTo(L.x0, yl(l.value));
      g.lineTo(L.x1, yl(l.value));
      g.stroke();
    }
    // Events and faults: a dashed grey line per event, a solid red one per fault.
    for (const e of this.events) {
      if (e.t < ta || e.t > tb) continue;
      g.strokeStyle = e.category === 'fault' ? 'rgba(214,39,40,0.8)' : 'rgba(90,90,90,0.6)';
      g.setLineDash(e.category === 'fault' ? [] : [3, 3]);
      g.beginPath();
      g.moveTo(X(e.t), L.y0);
      g.lineTo(X(e.t), L.y1);
      g.stroke();
    }
    const drawSeries = (defs, y, offset) => {
      defs.forEach((d, i) => {
        const v = this.series[d.key];
        g.strokeStyle = d.color ?? COLORS[(i + offset) % COLORS.length];
        g.setLineDash(d.dash ?? []);
        g.lineWidth = 1.3;
        g.beginPath();
        let pen = false;
        for (let k = 0; k < t.length; k++) {
          if (v[k] === null || !Number.isFinite(v[k])) { pen = false; continue; }
          const px = X(t[k]);
          const py = y(v[k]);
          if (pen) g.lineTo(px, py); else g.moveTo(px, py);
          pen = true;
        }
        g.stroke();
      });
    };
    drawSeries(left.present, yl, 0);
    if (right) drawSeries(right.present, Y(right.range), left.present.length);
    g.restore();

    // Axes, ticks, labels.
    g.setLineDash([]);
    g.lineWidth = 1;
    g.strokeStyle = '#888';
    g.strokeRect(L.x0, L.y0, L.x1 - L.x0, L.y1 - L.y0);
    g.fillStyle = '#333';
    g.font = '10px sans-serif';
    g.textAlign = 'right';
    for (const v of niceTicks(left.range[0], left.range[1], 4)) g.fillText(tickLabel(v), L.x0 - 3, yl(v) + 3);
    if (right) {
      g.textAlign = 'left';
      const yr = Y(right.range);
      for (const v of niceTicks(right.range[0], right.range[1], 4)) g.fillText(tickLabel(v), L.x1 + 3, yr(v) + 3);
    }
    g.textAlign = 'center';
    for (const v of niceTicks(ta, tb, 6)) g.fillText(tickLabel(v), X(v), L.y1 + 12);
    // The legend strip: title, then each series' colour and name (right axis ones marked).
    g.textAlign = 'left';
    g.font = 'bold 11px sans-serif';
    g.fillText(this.spec.title, 4, L.legendY - 2);
    let x = 8 + g.measureText(this.spec.title).width + 10;
    g.font = '10px sans-serif';
    const legend = left.present.map((d, i) => [d, i]).concat(right ? right.present.map((d, i) => [d, i + left.present.length, true]) : []);
    for (const [d, i, isRight] of legend) {
      g.strokeStyle = d.color ?? COLORS[i % COLORS.length];
      g.setLineDash(d.dash ?? []);
      g.beginPath();
      g.moveTo(x, L.legendY + 8);
      g.lineTo(x + 14, L.legendY + 8);
      g.stroke();
      const text = d.label + (isRight ? ' (right)' : '');
      g.fillText(text, x + 17, L.legendY + 11);
      x += 17 + g.measureText(text).width + 10;
    }
    g.setLineDash([]);
    // The cursor.
    if (this.cursor !== null && this.cursor >= ta && this.cursor <= tb) {
      g.strokeStyle = '#000';
      g.beginPath();
      g.moveTo(X(this.cursor), L.y0);
      g.lineTo(X(this.cursor), L.y1);
      g.stroke();
    }
  }
}
