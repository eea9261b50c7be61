// The camera's image plane: the field of view (the tracker's ±half_fov box), the gripper
// and the object as the camera sees them, their midpoint (the servo centres it) and a short
// trail. From the telemetry's img_* columns when the run has them; otherwise projected from
// the poses the server computed, which the panel says.
import { imageToPixel, inView } from './plot_math.js';

export class ImagePlane {
  constructor(canvas, note) {
    this.canvas = canvas;
    this.note = note;
    this.trail = [];
  }

  reset() { this.trail = []; }

  update(image) {
    const g = this.canvas.getContext('2d');
    const size = Math.min(this.canvas.clientWidth, this.canvas.clientHeight);
    const dpr = window.devicePixelRatio || 1;
    this.canvas.width = Math.round(this.canvas.clientWidth * dpr);
    this.canvas.height = Math.round(this.canvas.clientHeight * dpr);
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, this.canvas.clientWidth, this.canvas.clientHeight);
    const half = image.half_fov;
    const P = (p) => imageToPixel(p[0], p[1], half, size);
    const [x0, y0] = P([-half, -half]);
    const [x1, y1] = P([half, half]);
    g.fillStyle = '#fff';
    g.fillRect(x0, y0, x1 - x0, y1 - y0);
    g.strokeStyle = '#444';
    g.strokeRect(x0, y0, x1 - x0, y1 - y0);
    g.strokeStyle = '#ccc';
    const [cx, cy] = P([0, 0]);
    g.beginPath();
    g.moveTo(cx, y0); g.lineTo(cx, y1); g.moveTo(x0, cy); g.lineTo(x1, cy);
    g.stroke();
    g.fillStyle = '#333';
    g.font = '10px sans-serif';
    g.fillText(`field of view ±${half} (x = X/Z, y = Y/Z)`, x0 + 2, y1 + 11);
    this.trail.push(image);
    if (this.trail.length > 150) this.trail.shift();
    for (const [key, color] of [['gripper', '#2f6fdf'], ['object', '#d62728']]) {
      g.fillStyle = color;
      for (const im of this.trail) {
        if (!inView(im[key], 10)) continue;
        const [px, py] = P(im[key]);
        g.fillRect(px - 0.5, py - 0.5, 1.5, 1.5);
      }
      const p = image[key];
      if (inView(p, 10)) {
        const [px, py] = P(p);
        g.beginPath();
        g.arc(px, py, 5, 0, 2 * Math.PI);
        g.fill();
        g.fillText(key + (inView(p, half) ? '' : ' (out of view)'), px + 7, py - 5);
      }
    }
    const mid = image.midpoint ?? (inView(image.gripper, 10) && inView(image.object, 10)
      ? [(image.gripper[0] + image.object[0]) / 2, (image.gripper[1] + image.object[1]) / 2] : null);
    if (inView(mid, 10)) {
      const [px, py] = P(mid);
      g.strokeStyle = '#2ca02c';
      g.beginPath();
      g.moveTo(px - 6, py); g.lineTo(px + 6, py); g.moveTo(px, py - 6); g.lineTo(px, py + 6);
      g.stroke();
    }
    this.note.textContent = image.source === 'telemetry'
      ? 'features from the telemetry (img_* columns)'
      : 'no img_* columns in this telemetry: gripper and object projected from the arms\u2019 kinematics and the object pose, not the tracker\u2019s measurement';
  }
}
